"""The fastest-compliant-duration tables of docs/fastest.md from `bench --fastest` directories.

    python3 -m basereact.reports fastest IDEAL_HARD IDEAL_ISOLATED [FLIGHT_HARD FLIGHT_ISOLATED]

Each argument is a `bench --fastest --bases station` output directory (its fastest.csv), or
several joined by commas (DIR,RERUN): a later directory's rows replace the earlier ones' of the
same strategy and example (a rerun of some planners), and the speed-ups are recomputed against
the merged unoptimized row. Per rack, a Markdown table strategy x example whose cells read
"ideal / flight" (or "ideal" alone): the fastest compliant duration (s) and, in parentheses, the
speed-up over unoptimized's on the same example, rack and realism.
"""

import sys

from . import common

RACKS = ["hard", "isolated"]


def load(directories):
    """{(strategy, scenario): row} of the comma-joined directories' fastest.csv (later rows
    replace earlier ones), each with its speedup_vs_unoptimized recomputed."""
    rows = {}
    for directory in directories.split(","):
        for r in common.read_bench_csv(directory, "fastest.csv"):
            rows[(r["strategy"], r["scenario"])] = r
    for (_, sc), r in rows.items():
        ref = rows.get((common.REFERENCE_PLANNER, sc))
        both = ref is not None and ref["fastest_s"] and r["fastest_s"]
        r["speedup_vs_unoptimized"] = (
            f"{float(ref['fastest_s']) / float(r['fastest_s']):.6g}" if both else "")
    return rows


def cell(r):
    """One search's cell: the fastest duration (≤ when at the minimum) and its speed-up."""
    if r is None:
        return "–"
    if not r["fastest_s"]:
        return "none" if r["status"] == "none" else r["status"]
    text = f"{float(r['fastest_s']):.3g} s"
    if r["status"] == "at_min":
        text = "≤ " + text
    if r["speedup_vs_unoptimized"]:
        text += f" ({float(r['speedup_vs_unoptimized']):.2f}×)"
    if r["monotone"] == "0":
        text += " (not monotone)"
    return text


def table(ideal, flight=None, order=None):
    """The lines of one rack's table; strategies as they appear, sorted by `order`."""
    keys = list(ideal) + list(flight or {})
    strategies = common.ordered([st for st, _ in keys], order)
    scenarios = list(dict.fromkeys(sc for _, sc in keys))
    lines = common.table_header(["strategy"] + scenarios)
    for st in strategies:
        lines.append(common.table_row([st] + [
            cell(ideal.get((st, sc))) + (f" / {cell(flight.get((st, sc)))}" if flight else "")
            for sc in scenarios]))
    return lines


def report(dirs, order=None):
    """The markdown of docs/fastest.md's tables: dirs = [IDEAL_HARD, IDEAL_ISOLATED] or those
    and [FLIGHT_HARD, FLIGHT_ISOLATED] (each possibly "DIR,RERUN")."""
    if len(dirs) not in (2, 4):
        raise common.BadInput(f"fastest: 2 or 4 directories, not {len(dirs)}")
    order = common.resolve_order(order)
    loaded = [load(d) for d in dirs]
    flight = len(loaded) == 4
    what = "ideal / flight" if flight else "ideal"
    out = []
    for k, rack in enumerate(RACKS):
        out.append(f"{chr(10) if k else ''}### rack: {rack} — {what}\n")
        out += table(loaded[k], loaded[k + 2] if flight else None, order)
    return common.text(out)


def main(argv):
    """Prints report(argv); 2 unless 2 or 4 arguments."""
    if len(argv) not in (2, 4):
        print(__doc__, file=sys.stderr)
        return 2
    sys.stdout.write(report(argv))
    return 0

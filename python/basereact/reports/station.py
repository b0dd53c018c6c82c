"""Every strategy on the station base against the ISS requirements (docs/microgravity.md).

    python3 -m basereact.reports station BENCH...

BENCH is the out dir of `basereact bench --bases station --set sim.hold=100 --set
station.rack=...`. Reads each bench's results.csv and its runs' summary.json: per bench (rack),
a table of the strategies x examples with, per site, peak µg, worst-band margin and transient
margin (dB) and whether it complies.
"""

import json
import sys

from . import common


def cell(site):
    """One site's cell: peak µg, worst-band / transient margin (dB), complies."""
    ok = "yes" if site["compliant"] else "**no**"
    band = site["worst_band_margin_db"]
    band = "∞" if band is None else f"{band:+.1f}"
    transient = site["transient_margin_db"]
    transient = "∞" if transient is None else f"{transient:+.1f}"
    return f"{site['peak_ug']:.3g} µg, {band} / {transient} dB, {ok}"


def bench_report(bench, order):
    """The lines of one bench's (rack's) tables; planners as run, sorted by `order`."""
    bench = common.bench_dir(bench)
    rows = common.read_bench_csv(bench)
    planners = common.ordered(common.first_seen(rows), order)
    scenarios = sorted({r["scenario"] for r in rows})
    summaries = {}
    rack = "?"
    for r in rows:
        f = bench / "runs" / r["name"] / "summary.json"
        if r["status"] == "ok" and f.exists():
            j = json.loads(f.read_text())
            summaries[(r["scenario"], r["planner"])] = j
            rack = j["station"]["rack"]
        else:
            summaries[(r["scenario"], r["planner"])] = r
    sites = next((list(j["station"]["sites"]) for j in summaries.values() if "station" in j), [])
    out = [f"#### rack: {rack} — per site: peak |a|, worst-band / transient margin, complies\n"]
    for site in sites:
        out.append(f"**site `{site}`**\n")
        out += common.table_header(["strategy"] + scenarios)
        for p in planners:
            cells = []
            for sc in scenarios:
                j = summaries.get((sc, p))
                if j is None:
                    cells.append("-")
                elif "station" not in j:
                    cells.append(f"{j['status']}: {j.get('reason', '')[:60]}")
                else:
                    cells.append(cell(j["station"]["sites"][site]))
            out.append(common.table_row([p] + cells))
        out.append("")
    complying = {}
    for (sc, p), j in summaries.items():
        if "station" in j and all(s["compliant"] for s in j["station"]["sites"].values()):
            complying.setdefault(sc, []).append(p)
    out.append("Every site within both requirements:\n")
    for sc in scenarios:
        names = common.ordered(complying.get(sc, []), planners)
        out.append(f"- {sc}: {', '.join(names) or 'none'}")
    out.append("")
    return out


def report(benches, order=None):
    """The markdown of docs/microgravity.md's station tables, one section per bench."""
    order = common.resolve_order(order)
    return common.text([line for b in benches for line in bench_report(b, order)])


def main(argv):
    """Prints report(BENCH...); 2 without a bench."""
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    sys.stdout.write(report(argv))
    return 0

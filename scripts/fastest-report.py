#!/usr/bin/env python3
"""The fastest-compliant-duration tables of docs/fastest.md from `bench --fastest` directories.

  python3 scripts/fastest-report.py IDEAL_HARD IDEAL_ISOLATED FLIGHT_HARD FLIGHT_ISOLATED

Each argument is a `bench --fastest --bases station` output directory (its fastest.csv). Prints,
per rack, a Markdown table strategy x example whose cells read "ideal / flight": the fastest
compliant duration (s) and, in parentheses, the speed-up over unoptimized's on the same example,
rack and realism.
"""
import csv
import pathlib
import sys


def load(directory):
    rows = {}
    with open(pathlib.Path(directory) / "fastest.csv", newline="") as f:
        for r in csv.DictReader(f):
            rows[(r["strategy"], r["scenario"])] = r
    return rows


def cell(r):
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


def table(ideal, flight):
    strategies, scenarios = [], []
    for (st, sc) in list(ideal) + list(flight):
        if st not in strategies:
            strategies.append(st)
        if sc not in scenarios:
            scenarios.append(sc)
    lines = ["| strategy | " + " | ".join(scenarios) + " |",
             "|---|" + "---|" * len(scenarios)]
    for st in strategies:
        cells = [f"{cell(ideal.get((st, sc)))} / {cell(flight.get((st, sc)))}" for sc in scenarios]
        lines.append(f"| {st} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv):
    if len(argv) != 5:
        sys.exit(__doc__)
    ih, ii, fh, fi = (load(d) for d in argv[1:])
    print("### rack: hard — ideal / flight\n")
    print(table(ih, fh))
    print("\n### rack: isolated — ideal / flight\n")
    print(table(ii, fi))


if __name__ == "__main__":
    main(sys.argv)

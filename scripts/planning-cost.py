#!/usr/bin/env python3
"""Tables of a bench's planning cost in mj_steps (docs/planning-cost.md).

usage: planning-cost.py RESULTS.csv [RESULTS.csv ...] [--column plan_cost_steps_per_tick]

Prints Markdown: one row per planner, one column per scenario and base, each cell the run's
--column (default plan_cost_steps_per_tick: planning time per maneuver tick over one bare
mj_step; loop_cost_steps: the loop's time per tick over one mj_step; plan_rollout_ticks_per_tick:
the rollout ticks of planning per maneuver tick, counted, the same in every run); "-" for runs not ok. With
several results files (the same bench repeated, e.g. by bench/planning-cost.sh) each cell is the
median over them. Then the row of one bare mj_step (µs) per scenario and base (median over that
column's runs).
"""
import argparse
import csv
import statistics


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results", nargs="+")
    ap.add_argument("--column", default="plan_cost_steps_per_tick")
    a = ap.parse_args()
    cols, planners, cell, step = [], [], {}, {}
    for path in a.results:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            key = f"{r['scenario']} {r['base']}"
            if key not in cols:
                cols.append(key)
            if r["planner"] not in planners:
                planners.append(r["planner"])
            if r["status"] == "ok" and r.get(a.column):
                cell.setdefault((r["planner"], key), []).append(float(r[a.column]))
                step.setdefault(key, []).append(float(r["mj_step_us"]))
    print("| planner | " + " | ".join(cols) + " |")
    print("|---" * (len(cols) + 1) + "|")
    for p in planners:
        values = [cell.get((p, c)) for c in cols]
        print(f"| {p} | " + " | ".join(
            "-" if v is None else f"{statistics.median(v):.3g}" for v in values) + " |")
    print("| *mj_step (µs)* | " + " | ".join(
        f"{statistics.median(step[c]):.3g}" if c in step else "-" for c in cols) + " |")


if __name__ == "__main__":
    main()

"""Tables of a bench's planning cost in mj_steps (docs/planning-cost.md).

    python3 -m basereact.reports planning-cost RESULTS... [--column plan_cost_steps_per_tick]

RESULTS is a bench's results.csv or its directory. One row per planner, one column per scenario
and base, each cell the run's --column (default plan_cost_steps_per_tick: planning time per
maneuver tick over one bare mj_step; loop_cost_steps: the loop's time per tick over one mj_step;
plan_rollout_ticks_per_tick: the rollout ticks of planning per maneuver tick, counted, the same
in every run); "-" for runs not ok. With several results files (the same bench repeated, e.g.
by bench/planning-cost.sh) each cell is the median over them. Then the row of one bare mj_step
(µs) per scenario and base (median over that column's runs).
"""

import argparse
import statistics
import sys

from . import common


def report(results, column="plan_cost_steps_per_tick", order=None):
    """The markdown table of `column`'s median per planner and scenario/base over `results`
    (results.csv paths or bench directories); planners as run, sorted by `order`."""
    cols, planners, cell, step = [], [], {}, {}
    for path in results:
        for r in common.read_csv(common.results_path(path)):
            key = f"{r['scenario']} {r['base']}"
            if key not in cols:
                cols.append(key)
            planners.append(r["planner"])
            if r["status"] == "ok" and r.get(column):
                cell.setdefault((r["planner"], key), []).append(float(r[column]))
                step.setdefault(key, []).append(float(r["mj_step_us"]))
    out = common.table_header(["planner"] + cols)
    for p in common.ordered(planners, common.resolve_order(order)):
        values = [cell.get((p, c)) for c in cols]
        out.append(common.table_row([p] + [
            "-" if v is None else f"{statistics.median(v):.3g}" for v in values]))
    out.append(common.table_row(["*mj_step (µs)*"] + [
        f"{statistics.median(step[c]):.3g}" if c in step else "-" for c in cols]))
    return common.text(out)


def main(argv):
    """Prints report(RESULTS..., --column)."""
    ap = argparse.ArgumentParser(prog="python3 -m basereact.reports planning-cost",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("results", nargs="+", help="results.csv or bench directory")
    ap.add_argument("--column", default="plan_cost_steps_per_tick")
    a = ap.parse_args(argv)
    sys.stdout.write(report(a.results, a.column))
    return 0

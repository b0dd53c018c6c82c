"""Markdown tables of the `local` readings study (docs/local-example3.md) from bench results.

    python3 -m basereact.reports local-readings RESULTS... [--reference EX2_RESULTS]

RESULTS (a results.csv or its bench directory) is one bench of `local` and `unoptimized` with
sweeps over planners.local.redundant, planners.local.first_column, plan.path_kp and
plan.path_kd. Per scenario and base: a row per `local` run (partition x first-column reading x
gains) with step-sum G, int G, final joint speed, max path error and status, `unoptimized`'s
step-sum at the same gains and the ratio. With --reference (a bench of example 2 `local` with
the same first_column and gains sweeps) each row is also compared with example 2's `local`
step-sum at the same reading and gains, and the issue-15 verdict is given: "reproduces" =
unoptimized / local step-sum >= 100, below example 2's local step-sum, max path error < 1 mm and
final joint speed < 0.01 rad/s. The study is of `local` alone: its rows are `local`'s.
"""

import argparse
import math
import re
import sys

from . import common

DEFAULTS = {"planners.local.redundant": "[]", "planners.local.first_column": "measured",
            "plan.path_kp": "900", "plan.path_kd": "60"}
PATH_LIMIT = 1e-3     # m
SPEED_LIMIT = 1e-2    # rad/s
RATIO_LIMIT = 100


def sweep_values(text):
    """The sweep column ("k=v; k=v") as a dict, the defaults for the axes it does not name."""
    values = dict(DEFAULTS)
    for part in filter(None, (p.strip() for p in text.split(";"))):
        key, value = part.split("=", 1)
        values[key.strip()] = re.sub(r"\s+", "", value).strip("'\"")
    return values


def number(text):
    """text as a float, NaN when it is not a number."""
    try:
        return float(text)
    except ValueError:
        return math.nan


def fmt(x, digits=4):
    """x with `digits` significant digits, "—" for NaN."""
    return "—" if math.isnan(x) else f"{x:.{digits}g}"


def load(paths):
    """The rows of the results files (or bench directories), each with its sweep's values."""
    rows = []
    for path in paths:
        for r in common.read_csv(common.results_path(path)):
            r.update(sweep_values(r["sweep"]))
            rows.append(r)
    return rows


def gains(r):
    """A row's path gains as "kp/kd"."""
    return f'{r["plan.path_kp"]}/{r["plan.path_kd"]}'


def verdict(r, unopt, ref):
    """(ratio, reproduces) of one local row."""
    local = number(r["cost_step_sum"])  # a failed run's step-sum is of a part of the maneuver
    ratio = unopt / local if local > 0 and r["status"] == "ok" else math.nan
    ok = (r["status"] == "ok" and ratio >= RATIO_LIMIT and number(r["max_path_err"]) < PATH_LIMIT
          and number(r["final_joint_speed"]) < SPEED_LIMIT and (ref is None or local < ref))
    return ratio, ok


def table(rows, reference):
    """The markdown tables of the `local` rows of `rows` against `reference` (example 2's)."""
    unopt = {(r["scenario"], r["base"], gains(r)): number(r["cost_step_sum"])
             for r in rows if r["planner"] == "unoptimized"}
    ref = {(r["base"], r["planners.local.first_column"], gains(r)): number(r["cost_step_sum"])
           for r in reference if r["planner"] == "local"}
    out, best = [], {}
    groups = sorted({(r["scenario"], r["base"]) for r in rows if r["planner"] == "local"})
    for scenario, base in groups:
        out += [f"### {scenario}, {base}", "",
                "| partition (redundant) | first column | path kp/kd | step-sum G | ∫G | "
                "final joint speed (rad/s) | max path err (m) | status | unoptimized step-sum "
                "| ratio | ex. 2 local step-sum | reproduces |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in (r for r in rows if r["planner"] == "local" and (r["scenario"], r["base"])
                  == (scenario, base)):
            u = unopt.get((scenario, base, gains(r)), math.nan)
            e2 = ref.get((base, r["planners.local.first_column"], gains(r)))
            ratio, ok = verdict(r, u, e2)
            status = r["status"] if r["status"] == "ok" else f'{r["status"]}: {r["reason"][:40]}'
            partition = r["planners.local.redundant"].replace(",", ", ")
            out.append(
                f'| {partition if partition != "[]" else "automatic"} | '
                f'{r["planners.local.first_column"]} | {gains(r)} | '
                f'{fmt(number(r["cost_step_sum"]))} | {fmt(number(r["cost_integral"]))} | '
                f'{fmt(number(r["final_joint_speed"]), 3)} | '
                f'{fmt(number(r["max_path_err"]), 3)} | {status} | {fmt(u)} | {fmt(ratio, 3)} | '
                f'{fmt(e2) if e2 is not None else "—"} | {"**yes**" if ok else "no"} |')
            key = (scenario, base)
            if r["status"] == "ok" and (key not in best or ratio > best[key][0]):
                best[key] = (ratio, r)
        out.append("")
    out += ["### Criteria met per scenario and base", "",
            "| scenario | base | local runs | ok | path held (< 1 mm) | at rest (< 0.01 rad/s) | "
            "ratio >= 100 | reproduces |", "|---|---|---|---|---|---|---|---|"]
    for scenario, base in groups:
        group = [r for r in rows if r["planner"] == "local" and r["scenario"] == scenario
                 and r["base"] == base]
        ok = [r for r in group if r["status"] == "ok"]
        ratios = [verdict(r, unopt.get((scenario, base, gains(r)), math.nan),
                          ref.get((base, r["planners.local.first_column"], gains(r)))) for r in ok]
        out.append(f"| {scenario} | {base} | {len(group)} | {len(ok)} | "
                   f'{sum(number(r["max_path_err"]) < PATH_LIMIT for r in ok)} | '
                   f'{sum(number(r["final_joint_speed"]) < SPEED_LIMIT for r in ok)} | '
                   f"{sum(q >= RATIO_LIMIT for q, _ in ratios)} | {sum(v for _, v in ratios)} |")
    out += ["", "### Best ratio per scenario and base (ok runs)", "",
            "| scenario | base | partition | first column | path kp/kd | step-sum G | ratio | "
            "final joint speed | max path err |", "|---|---|---|---|---|---|---|---|---|"]
    for (scenario, base), (ratio, r) in sorted(best.items()):
        out.append(f'| {scenario} | {base} | {r["planners.local.redundant"].replace(",", ", ")} | '
                   f'{r["planners.local.first_column"]} | {gains(r)} | '
                   f'{fmt(number(r["cost_step_sum"]))} | {fmt(ratio, 3)} | '
                   f'{fmt(number(r["final_joint_speed"]), 3)} | '
                   f'{fmt(number(r["max_path_err"]), 3)} |')
    if reference:
        out += ["", "### Example 2 reference (`local`, `unoptimized`)", "",
                "| base | planner | first column | path kp/kd | step-sum G | final joint speed | "
                "max path err | status |", "|---|---|---|---|---|---|---|---|"]
        for r in reference:
            column = r["planners.local.first_column"] if r["planner"] == "local" else "—"
            out.append(f'| {r["base"]} | {r["planner"]} | {column} | {gains(r)} | '
                       f'{fmt(number(r["cost_step_sum"]))} | '
                       f'{fmt(number(r["final_joint_speed"]), 3)} | '
                       f'{fmt(number(r["max_path_err"]), 3)} | {r["status"]} |')
    return "\n".join(out) + "\n"


def report(results, reference=None):
    """The markdown of the study: table() of the results files against the reference's."""
    return table(load(results), load([reference]) if reference else [])


def main(argv):
    """Prints report(RESULTS..., --reference)."""
    parser = argparse.ArgumentParser(prog="python3 -m basereact.reports local-readings",
                                     description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="bench results.csv of examples 3 / 5")
    parser.add_argument("--reference", help="bench results.csv of example 2 (same sweeps)")
    args = parser.parse_args(argv)
    sys.stdout.write(report(args.results, args.reference))
    return 0

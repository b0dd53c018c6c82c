#!/usr/bin/env python3
"""The cost of a planner written in Python, as a ratio to the same planner in C++
(docs/python.md): the built-in `pseudoinverse` and basereact.examples.pseudoinverse's
`py-pseudoinverse` (the same law in NumPy), run alternately REPEATS times per example and base in
this process (basereact.run), medians.

Reported per example and base, from each run's summary (docs/planning-cost.md):
  plan_cost_steps_per_tick  planning CPU per maneuver tick, in mj_steps of the same model
                            measured in the same run (machine-independent)
  ratio                     Python's / C++'s
  law calls per tick        plan_rollout_ticks_per_tick (the same for both)
  overhead per call         (Python - C++) planning per law call, in mj_steps and in µs here
  run wall ratio            the whole run's wall_s, Python's / C++'s (what a user waits)

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python-planner-cost.py [--repeats N]
"""

import argparse
import statistics

import basereact
from basereact.examples.pseudoinverse import PyPseudoInverse


def measure(scenario, base, repeats):
    runs = {"pseudoinverse": [], "py-pseudoinverse": []}
    for _ in range(repeats):
        for planner in runs:
            runs[planner].append(basereact.run(scenario, planner=planner, base=base).summary)
    med = {p: {k: statistics.median(s[k] for s in rs)
               for k in ("plan_cost_steps_per_tick", "mj_step_us", "plan_rollout_ticks_per_tick",
                         "cost_integral", "wall_s")}
           for p, rs in runs.items()}
    return med["pseudoinverse"], med["py-pseudoinverse"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--scenarios", default="example1,example2,example3,example4,example5,"
                        "example6")
    args = parser.parse_args()
    basereact.register_planner(PyPseudoInverse)
    print("| example | base | C++ plan cost (mj_steps/tick) | Python | ratio | law calls/tick "
          "| overhead/call (mj_steps) | overhead/call (µs here) | run wall ratio |")
    print("|---|---|---|---|---|---|---|---|---|")
    ratios = []
    for scenario in args.scenarios.split(","):
        for base in ("mounted", "floating"):
            cpp, py = measure(scenario, base, args.repeats)
            calls = cpp["plan_rollout_ticks_per_tick"]
            ratio = py["plan_cost_steps_per_tick"] / cpp["plan_cost_steps_per_tick"]
            ratios.append(ratio)
            per_call = (py["plan_cost_steps_per_tick"] - cpp["plan_cost_steps_per_tick"]) / calls
            print(f"| {scenario} | {base} | {cpp['plan_cost_steps_per_tick']:.3g} | "
                  f"{py['plan_cost_steps_per_tick']:.3g} | {ratio:.1f}x | {calls:.3g} | "
                  f"{per_call:.3g} | {per_call * py['mj_step_us']:.3g} | "
                  f"{py['wall_s'] / cpp['wall_s']:.1f}x |")
    print(f"\nratio: median {statistics.median(ratios):.1f}x, range {min(ratios):.1f}x to "
          f"{max(ratios):.1f}x over {len(ratios)} example-base pairs, {args.repeats} repeats")


if __name__ == "__main__":
    main()

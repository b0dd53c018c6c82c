#!/usr/bin/env bash
# Planning cost as ratios to one bare mj_step, every planner on every example and base
# (docs/planning-cost.md; issue 26): the default bench REPEATS times (3), one run at a time
# (--jobs 1: the ratios are CPU-time ratios within each run, and one run at a time keeps the
# cores' contention out of them), then the median of each run's ratios.
#   bash bench/planning-cost.sh [OUT] [REPEATS] [bench options...]
#   bash bench/planning-cost.sh /tmp/cost 3 example6 --planners rns,global
# Prints plan_cost_steps_per_tick (planning per maneuver tick), loop_cost_steps (the loop per
# tick, planning excluded) and plan_rollout_ticks_per_tick (the planning's rollout ticks per
# maneuver tick: counted, not timed, so neither the machine nor the build moves it); the runs stay
# in OUT/1..REPEATS.
# Comparing two builds: run them interleaved (BASEREACT=... for each, one repeat at a time). A
# rebuild once moved a cell by up to +-30 % with the measured code unchanged (docs/planning-cost.md,
# "Round 4"; a code shift did not reproduce it, "Round 5"), and the runs of one binary spread by up
# to 1.2-1.7x, so a few percent is no evidence; a profile's drop in the functions a change touched
# is, and so is the counted table, which is exact.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-runs/planning-cost}"
repeats="${2:-3}"
shift $(($# >= 2 ? 2 : $#))
bin="${BASEREACT:-$here/build/basereact}"
results=()
for i in $(seq 1 "$repeats"); do
  "$bin" bench --no-figures --jobs 1 --quiet --out "$out/$i" "$@" >/dev/null
  results+=("$out/$i/results.csv")
done
report() {  # the planning-cost table of the benches (python/basereact/reports/planning_cost.py)
  PYTHONPATH="$here/python" BASEREACT_CLI="$bin" python3 -m basereact.reports planning-cost "$@"
}
echo "## plan_cost_steps_per_tick (median of $repeats, --jobs 1)"
report "${results[@]}"
echo
echo "## loop_cost_steps (median of $repeats, --jobs 1)"
report "${results[@]}" --column loop_cost_steps
echo
echo "## plan_rollout_ticks_per_tick (counted: the same in every run)"
report "${results[@]}" --column plan_rollout_ticks_per_tick

#!/usr/bin/env bash
# The shared execution rollout's cost alone (docs/planning-cost.md, "Speed-ups"): `unoptimized`
# with its held joints set (so that its Reset does no start search) costs one rollout tick per
# maneuver tick, plus its per-tick law (one LU, one sigma_min). Runs every example on both bases,
# --jobs 1, the held joints taken from a bench's summaries (REF: a bench directory with the
# automatic choice) and prints plan_cost_steps_per_tick per run.
# usage: scripts/rollout-cost.sh BINARY REF_BENCH_DIR OUT_DIR
set -euo pipefail
bin=$1 ref=$2 out=$3
for ex in 1 2 3 4 5 6; do
  for base in mounted floating; do
    held=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['planner_info']['held_joints'])" \
      "$ref/runs/example$ex-unoptimized-$base/summary.json")
    "$bin" bench "example$ex" --planners unoptimized --bases "$base" --jobs 1 --quiet \
      --no-figures --set "planners.unoptimized.held=$held" --out "$out/example$ex-$base" >/dev/null
    python3 -c "import json,sys; print(sys.argv[2], json.load(open(sys.argv[1]))['plan_cost_steps_per_tick'])" \
      "$out/example$ex-$base/runs/example$ex-unoptimized-$base/summary.json" "example$ex $base held=$held"
  done
done

#!/usr/bin/env bash
# The simulation loop's speed against MuJoCo's own mujoco-testspeed on the same model, measured
# back to back (issue 6 target: loop >= 60% of testspeed's steps/s). The loop is a run's tick
# loop (mj_forward + integration, control at every RK4 stage, measurement, CSV log) without the
# planner's time (summary.json loop_steps_per_s); testspeed steps the bare model (RK4, ctrl noise).
# Each side: the best of three runs (2 s hold + the maneuver; 20000 testspeed steps), interleaved.
# Usage: bash scripts/bench-sim.sh   (after a build into build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD:-build}/basereact
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf "%-10s %-9s %-22s %12s %12s %7s\n" scenario base model "loop steps/s" "testspeed" ratio
for case in example2:mounted:planar4_mounted example6:mounted:spatial7_mounted \
            example1:floating:planar3_floating example6:floating:spatial7_floating; do
  IFS=: read -r scenario base model <<<"$case"
  best=0 ref=0
  for i in 1 2 3; do  # the best of three of each, interleaved: these machines are noisy
    "$bin" run "$scenario" --planner unoptimized --base "$base" --set sim.hold=2 --out "$tmp/run" --quiet
    s=$(python3 -c "import json; print(round(json.load(open('$tmp/run/summary.json'))['loop_steps_per_s']))")
    [ "$s" -gt "$best" ] && best=$s
    r=$( (cd "$tmp" && mujoco-testspeed "$OLDPWD/models/$model.xml" 20000 1 0.01) |
         sed -n 's/ *Steps per second *: *//p' | cut -d. -f1)
    [ "$r" -gt "$ref" ] && ref=$r
  done
  printf "%-10s %-9s %-22s %12s %12s %7.2f\n" "$scenario" "$base" "$model" "$best" "$ref" \
    "$(python3 -c "print($best / $ref)")"
done

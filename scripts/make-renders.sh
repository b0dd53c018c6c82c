#!/usr/bin/env bash
# Regenerates renders/ (the figures of the README and docs/pictures.md) with the tool itself:
#   time-lapse of examples 2 and 3 under the paper's method (planner local), and example 3 under
#   local+rest; cost vs time for examples 2 vs 3 and 4 vs 5 under both (log scale).
# Usage: bash scripts/make-renders.sh   (after scripts/test.sh or a build into build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/basereact
runs=runs/renders
mkdir -p renders "$runs"
rest="--set planners.local.rest_weight=100"

for e in 2 3 4 5; do
  "$bin" run "example$e" --planner local --quiet --out "$runs/example$e-local"
  "$bin" run "example$e" --planner local $rest --quiet --out "$runs/example$e-local-rest"
done

for dir in example2-local example3-local example3-local-rest; do
  "$bin" render "$runs/$dir" --timelapse --poses 8 --timelapse-size 900x675
  cp "$runs/$dir/timelapse.png" "renders/timelapse_${dir//-/_}.png"
done

for pair in "2 3" "4 5"; do
  set -- $pair
  "$bin" plot "$runs/example$1-local" "$runs/example$2-local" \
    "$runs/example$1-local-rest" "$runs/example$2-local-rest" \
    --labels "example $1 local,example $2 local,example $1 local+rest,example $2 local+rest" \
    --log-cost --size 800x500 --title "Examples $1 and $2" --out "$runs/plots_$1_$2" >/dev/null
  cp "$runs/plots_$1_$2/cost.png" "renders/cost_example$1_vs_$2.png"
  cp "$runs/plots_$1_$2/cost.svg" "renders/cost_example$1_vs_$2.svg"
done
ls -l renders

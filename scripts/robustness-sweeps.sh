#!/bin/bash
# The robustness sweeps of docs/monte-carlo.md: Monte Carlo benches (`basereact bench --seeds N`)
# over model error and payload, then their tables and figures (basereact.reports robustness).
#
#   bash scripts/robustness-sweeps.sh [OUT] [SEEDS]     (default OUT runs/robustness, SEEDS 10)
#
# 1. gain: every arm planner's gain over unoptimized on examples 1, 3 and 6 (mounted base), the
#    hardware ideal and the model wrong: every link's mass, centre of mass and inertia drawn with
#    relative sigma (realism.knowledge.*_sigma) 0, 5, 10 or 20 % (one bench per sigma), and a
#    payload of 0, 1 or 5 times the arm's mass (realism.payload.arm_masses, a sweep axis) that the
#    planners know.
# 2. compensators: base-actuators and balancing-arm under the "flight" preset (sensors, motors,
#    valves), the same sigmas and payloads, examples 1, 3 and 6 on the mounted base: the fraction
#    of the arm's own reaction they leave, and how often they saturate.
# Each bench keeps summaries and logs of every 10th tick (no figures); resumable: run the same
# command again after an interruption.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/robustness}
seeds=${2:-10}
bin=build/basereact
[ -x "$bin" ] || bash scripts/build.sh

sigmas=(0 0.05 0.1 0.2)
payloads='realism.payload.arm_masses=[0, 1, 5]'

bench() {  # DIR ARGS...: one Monte Carlo bench, resumed when DIR holds an unfinished one
  local dir=$1
  shift
  local resume=()
  [ -f "$dir/bench.json" ] && resume=(--resume)
  "$bin" bench example1 example3 example6 --seeds "$seeds" --bases mounted --no-figures \
    --sweep "$payloads" --out "$dir" "${resume[@]}" "$@"
}

errors() {  # SIGMA: the --set options of a model error of relative sigma SIGMA
  echo "--set realism.knowledge.mass_sigma=$1 --set realism.knowledge.com_sigma=$1" \
    "--set realism.knowledge.inertia_sigma=$1"
}

start=$(date +%s)
for s in "${sigmas[@]}"; do
  # shellcheck disable=SC2046  # errors() prints separate words on purpose
  bench "$out/gain/sigma$s" --planners unoptimized,pseudoinverse,local,rns,horizon,global \
    $(errors "$s") || [ $? -eq 1 ]  # 1: some run not ok, a result (in the tables)
done
gain_s=$(($(date +%s) - start))
for s in "${sigmas[@]}"; do
  # shellcheck disable=SC2046
  bench "$out/compensators/sigma$s" --planners base-actuators,balancing-arm \
    --set 'realism.preset="flight"' $(errors "$s") || [ $? -eq 1 ]
done
total_s=$(($(date +%s) - start))
echo "robustness: gain sweep ${gain_s} s, compensator sweep $((total_s - gain_s)) s;" \
  "disk $(du -sh "$out" | cut -f1)"
PYTHONPATH=python BASEREACT_CLI="$bin" python3 -m basereact.reports robustness \
  "$out" | tee "$out/report.md"

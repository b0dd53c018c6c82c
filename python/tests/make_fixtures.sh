#!/usr/bin/env bash
# Remakes python/tests/fixtures/: tiny benches (examples 1 and 2, a few planners) trimmed to
# what the reports read (trim_fixtures.py). ~2 min on 2 cores.
#   bash python/tests/make_fixtures.sh [BASEREACT]     (default build/basereact)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
B=$(realpath "${1:-$here/../../build/basereact}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
P=unoptimized,rns,base-actuators,balancing-arm
C=(--no-figures --quiet --jobs 2)
run() { "$B" bench "$@" "${C[@]}" >/dev/null 2>&1 || [ $? -eq 1 ]; }  # 1: a run not ok
run example1 example2 --planners $P --out ideal
run example1 example2 --planners $P --out flight --set 'realism.preset="flight"' \
  --sweep 'seed=[1,2,3]'
run example1 example2 --planners $P --out mc --seeds 3 --set 'realism.preset="flight"'
for rack in hard isolated; do
  run example1 --planners $P --bases station --set sim.hold=100 --set "station.rack=\"$rack\"" \
    --out station-$rack
  run example1 --fastest --bases station --planners unoptimized,rns --tol 0.2 \
    --set "station.rack=\"$rack\"" --out fastest-$rack
done
for s in 0 0.1; do
  e=(--set realism.knowledge.mass_sigma=$s --set realism.knowledge.com_sigma=$s
     --set realism.knowledge.inertia_sigma=$s)
  m=(example1 --seeds 3 --bases mounted --sweep 'realism.payload.arm_masses=[0, 1]' "${e[@]}")
  run "${m[@]}" --planners unoptimized,pseudoinverse,rns --out robustness/gain/sigma$s
  run "${m[@]}" --planners base-actuators,balancing-arm --set 'realism.preset="flight"' \
    --out robustness/compensators/sigma$s
done
for ex in example1 example2; do
  run $ex --planners unoptimized,local --bases mounted --out local/$ex \
    --sweep 'planners.local.first_column=["measured","planned"]' --sweep 'plan.path_kp=[900, 400]'
done
rm -rf "$here/fixtures"
python3 "$here/trim_fixtures.py" "$tmp" "$here/fixtures"

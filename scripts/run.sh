#!/usr/bin/env bash
# Quick start, command 1: install, build, and run the main job — every paper example (example1 ...
# example6) with its scenario's planner and base — into runs/exampleK/ (log.csv, summary.json,
# model.xml, scenario.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin=${BUILD:-build}/basereact
out=${OUT:-runs}
for k in 1 2 3 4 5 6; do
  "$bin" run "example$k" --out "$out/example$k"
done
echo "run directories: $out/example1 ... $out/example6"

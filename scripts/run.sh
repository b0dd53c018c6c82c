#!/usr/bin/env bash
# Quick start, command 1: install, build, and run the main job — the head-to-head bench of every
# planner on every paper example (example1 ... example6) and both bases — into runs/bench/:
# results.md (planners ranked by the measured cost integral), results.csv, figures/ (plots and
# time-lapses) and runs/<scenario>-<planner>-<base>/ per run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin=${BUILD:-build}/basereact
out=${OUT:-runs/bench}
"$bin" bench --out "$out"
echo "table: $out/results.md   figures: $out/figures/"

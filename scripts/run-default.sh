#!/usr/bin/env bash
# The main job: every built-in paper example with its scenario's planner, on its base, into
# OUT/<example>/ (log.csv, summary.json, model.xml, scenario.toml), one summary line each.
set -euo pipefail
bin=${1:-build/basereact}
out=${2:-runs}
for k in 1 2 3 4 5 6; do
  "$bin" run "example$k" --out "$out/example$k"
done
echo "run directories: $out/example1 ... $out/example6"

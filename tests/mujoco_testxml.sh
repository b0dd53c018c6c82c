#!/usr/bin/env bash
# Loads MODEL with MuJoCo's own mujoco-testxml (load, save, reload, compare) in a scratch folder
# (the tool writes _tempfile_.xml beside the model) and fails unless the round trip is exact to
# 1e-9. mujoco-testxml exits 0 even on XML errors, so its output is what is checked.
set -euo pipefail
model=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cp "$model" "$dir/"
out=$(cd "$dir" && mujoco-testxml "$(basename "$model")" 2>&1)
echo "$out"
diff=$(echo "$out" | sed -n 's/^ *Max difference : *//p')
[ -n "$diff" ] || { echo "mujoco-testxml did not load $model" >&2; exit 1; }
awk -v d="$diff" 'BEGIN { exit !(d + 0 < 1e-9) }' || { echo "round-trip difference $diff" >&2; exit 1; }

#!/usr/bin/env bash
# Runs Debian 12's clang-tidy-14 with .clang-tidy (only readability-function-size, LineThreshold
# 80) over the sources of src/ and planners/ (their headers through HeaderFilterRegex), using
# BUILD/compile_commands.json (default build/; scripts/build.sh writes it).
# Exit 0 when no function is over the threshold; 1 with the findings and their count otherwise.
# Usage: bash scripts/check-tidy.sh [FILE.cc...]   (default: every .cc under src/ and planners/)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
clang_tidy=${CLANG_TIDY:-clang-tidy-14}
if ! command -v "$clang_tidy" >/dev/null; then
  echo "check-tidy: $clang_tidy not found (apt-get install clang-tidy-14)" >&2
  exit 2
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "check-tidy: no $build/compile_commands.json (run bash scripts/build.sh first)" >&2
  exit 2
fi
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files --cached --others --exclude-standard -- 'src/*.cc' 'planners/*.cc')
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# GCC's flags that clang does not know must not turn into errors
printf '%s\0' "${files[@]}" | xargs -0 -n 4 -P "${JOBS:-2}" "$clang_tidy" -p "$build" --quiet \
  --extra-arg=-Wno-unknown-warning-option >"$log" 2>/dev/null || true
# one finding per function, with its length (a header's function is reported once however many
# files include it)
mapfile -t findings < <(awk '
  /warning: function .* exceeds recommended size/ { w = $0; sub(/ \[readability-function-size\]/, "", w) }
  /note: [0-9]+ lines including/ && w != "" {
    n = $0; sub(/^.*note: /, "", n); print w ": " n; w = "" }' "$log" | sort -u)
if grep -qE 'error: ' "$log"; then
  grep -E 'error: ' "$log" | sort -u >&2
  echo "check-tidy: clang-tidy could not analyse every file (errors above)" >&2
  exit 2
fi
if [ ${#findings[@]} -gt 0 ]; then
  printf '%s\n' "${findings[@]}"
  echo "check-tidy: ${#findings[@]} functions over 80 lines in src/ and planners/" >&2
  exit 1
fi
echo "check-tidy: ${#files[@]} files, no function over 80 lines"

#!/usr/bin/env bash
# Checks that the C++ sources are formatted by .clang-format (Google style, 100 columns) with
# Debian 12's clang-format-14 (the version pinned so that CI and every machine agree).
# Exit 0 when clean; 1 with clang-format's findings (file:line) and a count otherwise.
# Fix them with:  bash scripts/check-format.sh --fix   (rewrites the files in place)
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$clang_format" >/dev/null; then
  echo "check-format: $clang_format not found (apt-get install clang-format-14)" >&2
  exit 2
fi
# tracked and new (not ignored) files, so a check before committing sees new sources too
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- \
  'src/*.cc' 'src/*.h' 'planners/*.cc' 'planners/*.h' 'tests/*.cc' 'tests/*.h' \
  'bench/*.cc' 'bench/*.h' 'fuzz/*.cc' 'fuzz/*.h' 'examples/*.cc' 'python/_core/*.cc' 'python/_core/*.h')
if [ "${1:-}" = "--fix" ]; then
  "$clang_format" -i --style=file "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
  exit 0
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
"$clang_format" --dry-run -Werror --style=file "${files[@]}" 2>"$log" || status=$?
if [ "$status" -ne 0 ]; then
  cat "$log" >&2
  findings=$(grep -c ': error: code should be clang-formatted' "$log" || true)
  bad_files=$(grep ': error: code should be clang-formatted' "$log" | cut -d: -f1 | sort -u | wc -l)
  echo "check-format: $findings findings in $bad_files of ${#files[@]} files" \
    "(bash scripts/check-format.sh --fix)" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files clean"

#!/usr/bin/env bash
# Doxygen over the installed public headers (BASEREACT_PUBLIC_HEADERS in cmake/install.cmake):
# fails on any warning, e.g. an undocumented function, member or parameter name (Doxyfile:
# WARN_IF_UNDOCUMENTED, WARN_AS_ERROR). The HTML goes to a temporary directory (OUT= keeps it).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v doxygen >/dev/null || bash scripts/install-deps.sh
headers=$(sed -n '/^set(BASEREACT_PUBLIC_HEADERS/,/)/p' cmake/install.cmake |
  sed 's/set(BASEREACT_PUBLIC_HEADERS//; s/)//' | tr -s ' \n' '\n' | grep '\.h$')
input=()
for h in $headers; do
  if [ -f "src/$h" ]; then input+=("src/$h"); else input+=("$h"); fi
done
out=${OUT:-$(mktemp -d)}
status=0
{ cat Doxyfile; echo "INPUT = ${input[*]}"; echo "OUTPUT_DIRECTORY = $out"; } |
  doxygen - >"$out/doxygen.log" 2>&1 || status=$?
[ -z "${OUT:-}" ] && trap 'rm -rf "$out"' EXIT
if [ "$status" -ne 0 ] || grep -q "warning:" "$out/doxygen.log"; then
  grep "warning:\|error:" "$out/doxygen.log" | head -100
  echo "check-docs: $(grep -c 'warning:' "$out/doxygen.log") Doxygen warnings in the public headers" >&2
  exit 1
fi
echo "check-docs: ${#input[@]} public headers, every entity documented"

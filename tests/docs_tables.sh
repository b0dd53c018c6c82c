#!/usr/bin/env bash
# ctest DocsTablesFresh: the tables that docs/ quotes from `basereact reproduce` are what this
# build's reproduce writes (scripts/update-docs.sh --check; wall-time cells aside).
# usage: docs_tables.sh BASEREACT_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
cd "$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0
"$bin" reproduce --out "$out/reproduce" --jobs 2 >"$out/log" 2>&1 || status=$?
# exit 1 is expected: two of its runs (local, example 3 at 10 and 80 steps) fail, as documented
if [ "$status" -ne 0 ] && [ "$status" -ne 1 ]; then
  tail -20 "$out/log"
  echo "docs_tables: reproduce exited $status" >&2
  exit 1
fi
BASEREACT=$bin bash scripts/update-docs.sh --check --from "reproduce=$out/reproduce"

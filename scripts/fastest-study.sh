#!/usr/bin/env bash
# The study of docs/fastest.md: every strategy's fastest compliant duration on examples 1-6 on
# the station base, hard-mounted and isolated rack, ideal and flight realism, then its tables.
#   bash scripts/fastest-study.sh [OUT]      # OUT defaults to runs/fastest; measured 2.4 h on 2 shared cores (docs/fastest.md)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/fastest}
bin=${BASEREACT:-build/basereact}
mkdir -p "$out"
for realism in ideal flight; do
  tol=0.05
  [ "$realism" = flight ] && tol=0.1  # flight probes cost 1.4-2x: a coarser bracket
  # flight logs carry the sensed columns: the 48 searches estimate ~1.2 GB, above the default 1024 MB
  for rack in hard isolated; do
    dir="$out/$realism-$rack"
    start=$(date +%s)
    "$bin" bench --fastest --bases station --set "station.rack=\"$rack\"" \
      --set "realism.preset=\"$realism\"" --tol "$tol" --max-log-mb 4096 --jobs "${JOBS:-2}" --out "$dir" \
      > "$dir.log" 2>&1 || true  # a search without an answer exits 1: a result, not a failure
    echo "$realism $rack (tol $tol): $(( $(date +%s) - start )) s" | tee -a "$out/times.txt"
  done
done
PYTHONPATH=python BASEREACT_CLI="$bin" python3 -m basereact.reports fastest \
  "$out/ideal-hard" "$out/ideal-isolated" "$out/flight-hard" "$out/flight-isolated" > "$out/tables.md"
echo "tables: $out/tables.md"

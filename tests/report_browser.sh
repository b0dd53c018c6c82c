#!/usr/bin/env bash
# ctest ReportBrowser: a small bench with figures and failed runs (example1 with control.kp=0:
# its stiff point, control.kd=3000, fails), then its report.html checked in headless Chromium
# (scripts/report-browser.mjs: console, images, links, sorting by ∫G, screenshot). Fails when
# node or the browser is missing: CI installs both (scripts/install-deps.sh).
# Usage: report_browser.sh BASEREACT SOURCE_DIR
set -euo pipefail
cli=$1
src=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/basereact_report_browser.XXXXXX")
trap 'rm -rf "$out"' EXIT
status=0
"$cli" bench example1 --planners unoptimized,pseudoinverse,local --bases mounted,floating \
  --set control.kp=0 --sweep 'control.kd=[40, 3000]' --jobs 2 --out "$out/bench" || status=$?
if [ "$status" -ne 1 ]; then  # 1: some run failed, as intended
  echo "report_browser: the bench exited $status (expected 1: its stiff runs fail)" >&2
  exit 1
fi
command -v node >/dev/null || { echo "report_browser: node is missing (apt-get install nodejs)" >&2; exit 1; }
node "$src/scripts/report-browser.mjs" "$out/bench/report.html"

#!/usr/bin/env bash
# report.html of the default bench in headless Chromium (docs/report.md): runs the default bench
# with its figures into OUT (default runs/report-check; an existing OUT/report.html is reused
# with --reuse), then scripts/report-browser.mjs: the checks of ctest ReportBrowser, the page's
# size against its images', its load time in the browser, and the screenshot
# renders/report/report.png.
# Usage: scripts/report-check.sh [--reuse] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
reuse=0
if [ "${1:-}" = "--reuse" ]; then reuse=1; shift; fi
out=${1:-runs/report-check}
if [ "$reuse" -eq 0 ] || [ ! -f "$out/report.html" ]; then
  build/basereact bench --out "$out" --jobs "${JOBS:-2}" || [ $? -eq 1 ]
fi
mkdir -p renders/report
node scripts/report-browser.mjs "$out/report.html" --screenshot renders/report/report.png \
  --json "$out/report-check.json"

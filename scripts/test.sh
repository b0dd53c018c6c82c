#!/usr/bin/env bash
# Quick start, command 2: install, build, and pass the test suite (GoogleTest through ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir "${BUILD:-build}" --output-on-failure -j"${JOBS:-2}"

#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (and LeakSanitizer), in
# BUILD (default build-asan/): GCC's sanitizers at -O1 without debug info (UBSan's
# instrumentation makes -O2 -g compile 5x slower than a plain build; -O1 is 1.8x), any report
# fails the test. The rooms are shared libraries linked with --no-undefined here
# (-DBASEREACT_SHARED_ROOMS=ON, cmake/rooms.cmake): a call from a room to one above it fails the
# link, which the plain static build cannot see. The Python module is not built here: an
# ASan-instrumented extension cannot be loaded into Debian's uninstrumented interpreter.
# Run by scripts/test.sh in CI (after the plain build passes); by hand: bash scripts/sanitize.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build-asan}
bash scripts/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DBASEREACT_SANITIZE=address,undefined -DBASEREACT_BUILD_BENCH=OFF \
  -DBASEREACT_SHARED_ROOMS=ON -DBASEREACT_PYTHON_MODULE=OFF >/dev/null
cmake --build "$build" -j"${JOBS:-2}"
# leaks inside Mesa's llvmpipe and fontconfig (loaded by OSMesa) are theirs, not ours.
# use_tls=0: LeakSanitizer's thread-stopping tracer crashes ("Tracer caught signal 11") while it
# reads the threads' TLS of a process that dlopen()ed the renderer (src/render/offscreen.cc), how
# often depending on the memory layout alone (a longer run-directory path turned it on); without
# the TLS scan the only report is the loader's own dlopen bookkeeping (lsan.supp)
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0:use_tls=0"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# DocsTablesFresh (label reproduce) reruns the whole Section V study, ReportBrowser (label browser)
# tests the page's script, not our C++ (ReportTest covers that here): both skipped
ctest --test-dir "$build" --output-on-failure -j"${JOBS:-2}" -LE "reproduce|browser" "$@"

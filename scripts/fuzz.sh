#!/usr/bin/env bash
# Bounded libFuzzer run of fuzz/scenario_fuzzer.cc (scenario files, option values, MJCF), with
# AddressSanitizer + UndefinedBehaviorSanitizer, built by clang into BUILD (default build-fuzz/).
#   bash scripts/fuzz.sh            # 120 s
#   SECONDS_TOTAL=600 bash scripts/fuzz.sh
# Seeds: the shipped scenarios, models and override lines (fuzz/seeds/). Findings (crash-*,
# timeout-*, oom-*) land in fuzz/findings/; the corpus grows in BUILD/corpus/. Exit status: 0
# when nothing was found.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build-fuzz}
bash scripts/install-deps.sh
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q clang libclang-rt-14-dev >/dev/null
fi
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBASEREACT_FUZZ=ON \
  -DBASEREACT_SANITIZE=address,undefined,fuzzer-no-link -DBASEREACT_BUILD_TESTS=OFF \
  -DBASEREACT_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target scenario_fuzzer

# seed corpus: mode byte + content
corpus="$build/corpus"
mkdir -p "$corpus" fuzz/findings
for f in scenarios/*.toml; do { printf '\x00'; cat "$f"; } > "$corpus/scenario-$(basename "$f")"; done
for f in models/planar3_mounted.xml models/spatial7_floating.xml models/planar4_mounted_devices.xml; do
  { printf '\x02'; cat "$f"; } > "$corpus/mjcf-$(basename "$f")"
done
for f in fuzz/seeds/*; do cp "$f" "$corpus/"; done

export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
"$build/scenario_fuzzer" "$corpus" -max_total_time="${SECONDS_TOTAL:-120}" -timeout=20 \
  -rss_limit_mb=4096 -max_len=65536 -artifact_prefix=fuzz/findings/ -print_final_stats=1 \
  >"$build/fuzz.log" 2>&1 && status=0 || status=$?
grep -E "^(basereact|fuzz):|ERROR|SUMMARY|stat::|Test unit written|Done" "$build/fuzz.log" || true
echo "full log: $build/fuzz.log"
exit $status

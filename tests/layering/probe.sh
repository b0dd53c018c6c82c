#!/usr/bin/env bash
# LayeringEnforcedByBuild: an include that goes up fails the build (cmake/rooms.cmake). Builds
# three probe targets of tests/CMakeLists.txt, each compiled with one room's usage requirements
# alone: the control (sim includes the rooms below it) must compile; the two that include a room
# above theirs must fail, and fail for that reason ("No such file or directory" naming the
# header), not another. Usage: probe.sh CMAKE BUILD_DIR
set -uo pipefail
cmake=$1 build=$2
fail() { echo "LayeringEnforcedByBuild: $*" >&2; exit 1; }
out=$("$cmake" --build "$build" --target layering_probe_sim_includes_below 2>&1) ||
  fail "the control (sim including the rooms below it) did not compile:"$'\n'"$out"
for probe in "model_includes_sim sim/runner.h" "planners_includes_io io/scenario.h"; do
  set -- $probe
  if out=$("$cmake" --build "$build" --target "layering_probe_$1" 2>&1); then
    fail "layering_probe_$1 compiled: $2 is reachable from a room below it"
  fi
  grep -q "$2: No such file or directory" <<<"$out" ||
    fail "layering_probe_$1 failed, but not for want of $2:"$'\n'"$out"
  echo "layering_probe_$1: $2 unreachable, as it must be"
done
echo "layering_probe_sim_includes_below: compiled"

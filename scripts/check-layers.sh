#!/usr/bin/env bash
# The include layers of the library, lowest first: src/sys (nothing of ours), src/core,
# src/io, src/optim, planners, src/assembly, then render and app. Fails listing every include that runs
# upward (ctest: LayeringHolds).
set -euo pipefail
cd "$(dirname "$0")/.."
status=0
check() {  # check DIR FORBIDDEN-REGEX: no file under DIR includes a matching "path"
  local hits
  hits=$(grep -rnE "^#include \"($2)/" "$1" --include='*.h' --include='*.cc' || true)
  if [ -n "$hits" ]; then
    echo "$1 must not include $2:"
    echo "$hits"
    status=1
  fi
}
check src/sys 'core|io|optim|planners|assembly|render|app'
check src/core 'io|optim|planners|assembly|render|app'
check src/io 'optim|planners|assembly|render|app'
check src/optim 'io|planners|assembly|render|app'
check planners 'assembly|render|app'
check src/assembly 'render|app'
check src/render 'assembly|app'
exit $status

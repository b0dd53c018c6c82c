#!/usr/bin/env bash
# The layering the build cannot see (ctest: LayeringHolds). The build enforces the rooms' order
# (cmake/rooms.cmake: a room reaches only the include roots of the rooms it links;
# LayeringEnforcedByBuild shows it), but a relative or absolute path reaches any file: so every
# include of ours names its room ("model/arm.h", "tests/fixture.h"): never "../", "./", "/" or a
# bare file name (found beside the including file whatever its room).
set -euo pipefail
cd "$(dirname "$0")/.."
hits=$(grep -rnE '^#include "(\.\./|\./|/|[a-z_]+\.h")' src planners tests bench fuzz examples python \
  --include='*.h' --include='*.cc' || true)
if [ -n "$hits" ]; then
  echo "an include by a relative path or a bare name (name its room instead):"
  echo "$hits"
  exit 1
fi

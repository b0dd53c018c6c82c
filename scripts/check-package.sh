#!/usr/bin/env bash
# The installed package, end to end (issue 22; docs/own-planner.md): installs BUILD (default
# build/, already built) to a temporary prefix, configures and builds examples/my_planner against
# it with find_package(basereact), and benches its planner against two built-in ones from a
# directory outside the tree (the data found relative to the prefix); the table must list all
# three, each run ok. Then the public headers' Doxygen check (scripts/check-docs.sh). ~1-2 min.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${BUILD:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S examples/my_planner -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  "${launcher[@]}" >/dev/null
cmake --build "$tmp/build" -j"${JOBS:-2}" >/dev/null

# From elsewhere, without the source tree's data: the package's share/basereact serves.
cd "$tmp"
unset BASEREACT_DATA_DIR
planners=my-planner,unoptimized,pseudoinverse
"$tmp/build/my_planner" list | grep -q "my-planner"
"$tmp/build/my_planner" bench example1 --planners "$planners" --bases mounted,floating \
  --no-figures --jobs "${JOBS:-2}" --out "$tmp/bench" >"$tmp/bench.log" 2>&1 || {
  cat "$tmp/bench.log"; echo "check-package: the bench failed" >&2; exit 1; }
csv="$tmp/bench/results.csv"
# results.csv: id,name,scenario,point,sweep,planner,strategy,base,status,...
for p in ${planners//,/ }; do
  rows=$(awk -F, -v p="$p" 'NR > 1 && $6 == p && $9 == "ok"' "$csv" | wc -l)
  if [ "$rows" -ne 2 ]; then
    cat "$csv"; echo "check-package: $p has $rows ok rows in results.csv, not 2" >&2; exit 1
  fi
done
if grep -q "my-planner" "$tmp/bench/results.md"; then :; else
  echo "check-package: results.md lacks my-planner" >&2; exit 1
fi
# The runs read the package's models (summary.json records the model's path), and
# BASEREACT_DATA_DIR overrides that; the installed CLI finds the package's data too.
grep -q "\"$tmp/prefix/share/basereact/models/" "$tmp"/bench/runs/*/summary.json || {
  echo "check-package: the bench's runs did not read $tmp/prefix/share/basereact" >&2; exit 1; }
BASEREACT_DATA_DIR="$root" "$tmp/build/my_planner" run example1 --planner my-planner --quiet \
  --out "$tmp/env-run"
grep -q "\"$root/models/" "$tmp/env-run/summary.json" || {
  echo "check-package: BASEREACT_DATA_DIR=$root was not used" >&2; exit 1; }
"$tmp/prefix/bin/basereact" run example1 --planner pseudoinverse --quiet --out "$tmp/cli-run"
grep -q "\"$tmp/prefix/share/basereact/models/" "$tmp/cli-run/summary.json" || {
  echo "check-package: the installed basereact did not read its prefix's data" >&2; exit 1; }
# The installed Python module (docs/python.md): from the prefix, outside the tree, it reads the
# prefix's data and benches a Python planner beside a built-in one run by the prefix's CLI.
cat >"$tmp/check_module.py" <<'PY'
import sys
import basereact
from basereact.examples.pseudoinverse import PyPseudoInverse
tmp = sys.argv[1]
assert basereact.__file__.startswith(tmp + "/prefix/lib/python3/dist-packages/"), basereact.__file__
r = basereact.run("example1", planner="horizon")
assert r.ok and r.summary["model"].startswith(tmp + "/prefix/share/basereact/models/"), r.summary
basereact.register_planner(PyPseudoInverse)
b = basereact.bench(["example1"], planners=["py-pseudoinverse", "unoptimized"], bases="mounted",
                    out=tmp + "/py-bench", figures=False, quiet=True)
assert b.status == 0 and sorted(row["planner"] for row in b.rows) == \
    ["py-pseudoinverse", "unoptimized"], b.rows
PY
PYTHONPATH="$tmp/prefix/lib/python3/dist-packages" /usr/bin/python3 "$tmp/check_module.py" "$tmp" || {
  echo "check-package: the installed Python module failed" >&2; exit 1; }
echo "check-package: installed to a prefix, built examples/my_planner, benched $planners, and the Python module: ok"
cd "$root"
bash scripts/check-docs.sh

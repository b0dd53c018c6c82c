// Shared main of the benchmark programs: each *_bench.cc defines RegisterBenchmarks() (an
// explicit registration, no static initializers) and links this file, which registers the
// built-in strategies first (planners/planners.h).
#include <benchmark/benchmark.h>

#include "planners/planners.h"

namespace basereact {
void RegisterBenchmarks();
}  // namespace basereact

int main(int argc, char** argv) {
  basereact::RegisterBuiltinPlanners();
  basereact::RegisterBenchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Shared main of the benchmark programs: each *_bench.cc defines RegisterBenchmarks() (an
// explicit registration, no static initializers) and links this file.
#include <benchmark/benchmark.h>

namespace basereact {
void RegisterBenchmarks();
}  // namespace basereact

int main(int argc, char** argv) {
  basereact::RegisterBenchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

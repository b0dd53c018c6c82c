// Speed of planner `global` (Google Benchmark): its one search, from the initial state, on
// examples 1-6, both bases, both modes.
//   build/bench/global_bench
//   build/bench/global_bench --benchmark_filter=example6
// GlobalSearch/<mode>/exampleK/<base>: the first Plan call (warm start + the whole NLopt search;
// Reset before each, untimed), in wall time. Counters: the maneuver's duration (maneuver_s),
// the search's share of it (realtime_ratio, < 1 is faster than the maneuver), cost rollouts
// (evals), gradient evaluations (iterations), the wall time of one rollout (eval_us) and of the
// warm start's prediction (warm_ms), the NLopt result code. Ratios measured in one run are what
// to compare on these noisy 2-core machines.
#include <benchmark/benchmark.h>

#include <string>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "planners/global/global.h"
#include "sim/runner.h"

namespace basereact {
namespace {

void BM_GlobalSearch(benchmark::State& state, int example, std::string base, std::string mode) {
  auto run = PrepareRun(
      LoadScenario("example" + std::to_string(example),
                   {"planner=global", "base=" + base, "planners.global.mode=\"" + mode + "\""}));
  auto* planner = dynamic_cast<GlobalPlanner*>(run->planner.get());
  PlannerState s;
  s.qpos = run->setup.planner.qpos0;
  s.qvel = run->setup.planner.qvel0;
  JointPlan plan;
  double evals = 0, iterations = 0, search_s = 0, warm_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    planner->Reset(run->setup.planner);
    state.ResumeTiming();
    planner->Plan(s, &plan);
    benchmark::DoNotOptimize(plan.end_time());
    const GlobalPlanner::Result& r = planner->result();
    evals += r.evals;
    iterations += r.iterations;
    search_s += r.search_s;
    warm_s += r.warm_s;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["maneuver_s"] = run->path->duration();
  state.counters["realtime_ratio"] = search_s / n / run->path->duration();
  state.counters["evals"] = evals / n;
  state.counters["iterations"] = iterations / n;
  state.counters["eval_us"] = evals > 0 ? 1e6 * (search_s - warm_s) / evals : 0;
  state.counters["warm_ms"] = 1e3 * warm_s / n;
  state.counters["nlopt_status"] = planner->result().status;
}

}  // namespace

// Explicit registration, called by bench_main.cc.
void RegisterBenchmarks() {
  for (const char* mode : {"path", "free_path"}) {
    for (int example = 1; example <= 6; ++example) {
      for (const char* base : {"mounted", "floating"}) {
        std::string name =
            std::string("GlobalSearch/") + mode + "/example" + std::to_string(example) + "/" + base;
        benchmark::RegisterBenchmark(name.c_str(), BM_GlobalSearch, example, std::string(base),
                                     std::string(mode))
            ->Unit(benchmark::kMillisecond)
            ->Iterations(3);
      }
    }
  }
}

}  // namespace basereact

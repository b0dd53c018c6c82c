// Speed of planner `horizon` (Google Benchmark) on examples 1, 3, 5, 6, both bases.
//   build/horizon_bench
//   build/horizon_bench --benchmark_filter=Maneuver
// HorizonFirstStep: the first planning call of a run (cold start, horizon = the whole maneuver:
// the most expensive call). HorizonManeuver: a whole run through basereact::Run; its counters
// are the sum of Plan times over the maneuver divided by the maneuver's duration (realtime_ratio,
// < 1 is faster than real time), cost evaluations per planning call and the wall time of one
// evaluation. Ratios measured in one run are what to compare on these noisy 2-core machines.
#include <benchmark/benchmark.h>

#include <string>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "planners/horizon/horizon.h"
#include "sim/runner.h"

namespace basereact {
namespace {

std::unique_ptr<PreparedRun> Prepare(int example, const std::string& base) {
  return PrepareRun(
      LoadScenario("example" + std::to_string(example), {"planner=horizon", "base=" + base}));
}

// The first planning call from the initial state (Reset before each, untimed).
void BM_HorizonFirstStep(benchmark::State& state, int example, std::string base) {
  auto run = Prepare(example, base);
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
  PlannerState s;
  s.qpos = run->setup.planner.qpos0;
  s.qvel = run->setup.planner.qvel0;
  JointPlan plan;
  long evals = 0;
  double eval_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    planner->Reset(run->setup.planner);
    state.ResumeTiming();
    planner->Plan(s, &plan);
    benchmark::DoNotOptimize(plan.end_time());
    evals += planner->total_evals();
    eval_s += planner->total_eval_s();
  }
  state.counters["evals_per_step"] = static_cast<double>(evals) / state.iterations();
  state.counters["eval_us"] = evals > 0 ? 1e6 * eval_s / evals : 0;
  state.counters["nlopt_status"] = planner->last_status();
}

// A whole run; the planning time (sum of Plan calls) against the maneuver's duration.
void BM_HorizonManeuver(benchmark::State& state, int example, std::string base) {
  auto run = Prepare(example, base);
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
  double plan_s = 0, ratio = 0;
  long evals = 0, calls = 0;
  double eval_s = 0;
  for (auto _ : state) {
    RunResult r = Run(run->setup, *run->planner, {});
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    plan_s += r.plan_wall_s;
    ratio = std::max(ratio, r.plan_wall_s / run->path->duration());
    calls += r.plan_calls;
    evals += planner->total_evals();
    eval_s += planner->total_eval_s();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["maneuver_s"] = run->path->duration();
  state.counters["plan_s"] = plan_s / n;
  state.counters["realtime_ratio"] = plan_s / n / run->path->duration();
  state.counters["worst_ratio"] = ratio;
  state.counters["evals_per_step"] = calls > 0 ? static_cast<double>(evals) / calls : 0;
  state.counters["eval_us"] = evals > 0 ? 1e6 * eval_s / evals : 0;
}

}  // namespace

// Explicit registration, called by bench_main.cc.
void RegisterBenchmarks() {
  for (int example : {1, 3, 5, 6}) {
    for (const char* base : {"mounted", "floating"}) {
      std::string name = "example" + std::to_string(example) + "/" + base;
      benchmark::RegisterBenchmark(("HorizonFirstStep/" + name).c_str(), BM_HorizonFirstStep,
                                   example, std::string(base))
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("HorizonManeuver/" + name).c_str(), BM_HorizonManeuver, example,
                                   std::string(base))
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
    }
  }
}

}  // namespace basereact

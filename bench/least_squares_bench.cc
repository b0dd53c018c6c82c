// Which Levenberg-Marquardt for `horizon` (Google Benchmark): ours (optim::LevenbergMarquardt,
// the default) against Eigen's MINPACK port (optim::EigenLevenbergMarquardt), whole runs on
// examples 1-6, both bases.
//   build/bench/least_squares_bench
// HorizonLM/<ours|eigen>/exampleK/<base>: one run through basereact::Run. Counters: the measured
// integral of G (cost_integral, N^2 s), cost evaluations (rollouts) over the run (evals) and per
// planning call (evals_per_call). The better method reaches the lower integral with fewer
// rollouts. HorizonFirstCallLM/...: the first planning call alone (predicted horizon_cost,
// evals, nlopt_status).
#include <benchmark/benchmark.h>

#include <string>

#include "assembly/prepare_run.h"
#include "core/runner.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "planners/horizon/horizon.h"

namespace basereact {
namespace {

void BM_HorizonLM(benchmark::State& state, int example, std::string base, bool eigen) {
  auto run = PrepareRun(
      LoadScenario("example" + std::to_string(example), {"planner=horizon", "base=" + base}));
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
  planner->set_least_squares(eigen ? HorizonPlanner::LeastSquaresMethod::kEigen
                                   : HorizonPlanner::LeastSquaresMethod::kOwn);
  double cost = 0, evals = 0, calls = 0;
  for (auto _ : state) {
    SummaryStats stats;
    RunResult r = Run(run->setup, *run->planner, {&stats});
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    cost = stats.cost_integral();
    evals = static_cast<double>(planner->total_evals());
    calls = r.plan_calls;
  }
  state.counters["cost_integral"] = cost;
  state.counters["evals"] = evals;
  state.counters["evals_per_call"] = calls > 0 ? evals / calls : 0;
}

// The first planning call alone (cold start, horizon = the whole maneuver): its predicted
// integral of G (horizon_cost) and cost evaluations.
void BM_HorizonFirstCallLM(benchmark::State& state, int example, std::string base, bool eigen) {
  auto run = PrepareRun(
      LoadScenario("example" + std::to_string(example), {"planner=horizon", "base=" + base}));
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
  planner->set_least_squares(eigen ? HorizonPlanner::LeastSquaresMethod::kEigen
                                   : HorizonPlanner::LeastSquaresMethod::kOwn);
  PlannerState s;
  s.qpos = run->setup.planner.qpos0;
  s.qvel = run->setup.planner.qvel0;
  JointPlan plan;
  for (auto _ : state) {
    planner->Reset(run->setup.planner);
    planner->Plan(s, &plan);
  }
  state.counters["horizon_cost"] = planner->last_horizon_cost();
  state.counters["evals"] = planner->last_evals();
  state.counters["nlopt_status"] = planner->last_status();
}

}  // namespace

// Explicit registration, called by bench_main.cc.
void RegisterBenchmarks() {
  for (int example = 1; example <= 6; ++example) {
    for (const char* base : {"mounted", "floating"}) {
      for (bool eigen : {false, true}) {
        std::string name = std::string("HorizonLM/") + (eigen ? "eigen" : "ours") + "/example" +
                           std::to_string(example) + "/" + base;
        benchmark::RegisterBenchmark(name.c_str(), BM_HorizonLM, example, std::string(base), eigen)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
        benchmark::RegisterBenchmark(("HorizonFirstCallLM/" + name.substr(10)).c_str(),
                                     BM_HorizonFirstCallLM, example, std::string(base), eigen)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
      }
    }
  }
}

}  // namespace basereact

// Which Levenberg-Marquardt for `horizon` (Google Benchmark): ours (optim::LevenbergMarquardt,
// the default, with its Broyden updates), ours with the Jacobian evaluated at every iteration
// (broyden_updates = 0, before 2026-12-18) and Eigen's MINPACK port
// (optim::EigenLevenbergMarquardt), whole runs on examples 1-6, both bases.
//   build/bench/least_squares_bench
// HorizonLM/<ours|ours-no-broyden|eigen>/exampleK/<base>: one run through basereact::Run. Counters:
// the measured integral of G (cost_integral, N^2 s), cost evaluations (rollouts) over the run
// (evals) and per planning call (evals_per_call). The better method reaches the lower integral with
// fewer rollouts. HorizonFirstCallLM/...: the first planning call alone (predicted horizon_cost,
// evals, nlopt_status).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "planners/horizon/horizon.h"
#include "sim/runner.h"

namespace basereact {
namespace {

enum class Method { kOurs, kOursNoBroyden, kEigen };

const char* MethodName(Method method) {
  switch (method) {
    case Method::kOurs:
      return "ours";
    case Method::kOursNoBroyden:
      return "ours-no-broyden";
    case Method::kEigen:
      return "eigen";
  }
  return "";
}

// The run's planner set to `method`.
std::unique_ptr<PreparedRun> PrepareHorizon(int example, const std::string& base, Method method) {
  std::vector<std::string> overrides = {"planner=horizon", "base=" + base};
  if (method == Method::kOursNoBroyden) overrides.push_back("planners.horizon.broyden_updates=0");
  auto run = PrepareRun(LoadScenario("example" + std::to_string(example), overrides));
  dynamic_cast<HorizonPlanner*>(run->planner.get())
      ->set_least_squares(method == Method::kEigen ? HorizonPlanner::LeastSquaresMethod::kEigen
                                                   : HorizonPlanner::LeastSquaresMethod::kOwn);
  return run;
}

void BM_HorizonLM(benchmark::State& state, int example, std::string base, Method method) {
  auto run = PrepareHorizon(example, base, method);
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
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
void BM_HorizonFirstCallLM(benchmark::State& state, int example, std::string base, Method method) {
  auto run = PrepareHorizon(example, base, method);
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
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
      for (Method method : {Method::kOurs, Method::kOursNoBroyden, Method::kEigen}) {
        std::string name = std::string("HorizonLM/") + MethodName(method) + "/example" +
                           std::to_string(example) + "/" + base;
        benchmark::RegisterBenchmark(name.c_str(), BM_HorizonLM, example, std::string(base), method)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
        benchmark::RegisterBenchmark(("HorizonFirstCallLM/" + name.substr(10)).c_str(),
                                     BM_HorizonFirstCallLM, example, std::string(base), method)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
      }
    }
  }
}

}  // namespace basereact

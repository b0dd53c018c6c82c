// Speed of the testbed's pieces on the paper's examples (Google Benchmark; not timed tests).
//   build/run_bench                       all
//   build/run_bench --benchmark_filter=Plan
// Ratios measured in one run are what to compare on these noisy 2-core machines.
#include <benchmark/benchmark.h>

#include <string>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "planners/planners.h"
#include "sim/controller.h"
#include "sim/runner.h"

namespace basereact {
namespace {

std::unique_ptr<PreparedRun> Prepare(int example, const std::string& planner,
                                     const std::string& base) {
  return PrepareRun(
      LoadScenario("example" + std::to_string(example), {"planner=" + planner, "base=" + base}));
}

// One planning call from the initial state: one paper planner step of reference (one tick for
// planners that plan every tick, e.g. rns; see ticks_per_plan).
void BM_PlanStep(benchmark::State& state, int example, std::string planner, std::string base) {
  auto run = Prepare(example, planner, base);
  run->planner->Reset(run->setup.planner);
  PlannerState s;
  s.qpos = run->setup.planner.qpos0;
  s.qvel = run->setup.planner.qvel0;
  JointPlan plan;
  for (auto _ : state) {
    run->planner->Plan(s, &plan);
    benchmark::DoNotOptimize(plan.end_time());
  }
  state.counters["ticks_per_plan"] = plan.size();
}

// The tracking controller's torque computation (runs once per RK4 stage).
void BM_ControllerTorque(benchmark::State& state, int example, std::string base) {
  auto run = Prepare(example, "pseudoinverse", base);
  run->planner->Reset(run->setup.planner);
  PlannerState s;
  s.qpos = run->setup.planner.qpos0;
  s.qvel = run->setup.planner.qvel0;
  JointPlan plan;
  run->planner->Plan(s, &plan);
  TrackingController controller(run->model.get(), run->arm, run->setup.tracking);
  DataPtr d = MakeData(run->model.get());
  mju_copy(d->qpos, s.qpos.data(), run->model->nq);
  mj_forward(run->model.get(), d.get());  // Compute uses d's position and velocity stages
  for (auto _ : state) {
    controller.Compute(d.get(), plan, d->ctrl);
    benchmark::DoNotOptimize(d->ctrl[0]);
  }
}

// A whole run (plan + control + RK4 + measurement), no files written.
void BM_WholeRun(benchmark::State& state, int example, std::string planner, std::string base) {
  auto run = Prepare(example, planner, base);
  long steps = 0;
  for (auto _ : state) {
    RunResult r = Run(run->setup, *run->planner, {});
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    steps = r.sim_steps;
  }
  state.counters["sim_steps"] = steps;
  state.counters["maneuver_s"] = run->path->duration();
}

}  // namespace

// Explicit registration, called by bench_main.cc.
void RegisterBenchmarks() {
  for (int example : {1, 3, 5, 6}) {
    for (const char* base : {"mounted", "floating"}) {
      for (const PlannerEntry& entry : PlannerList()) {
        const std::string& planner = entry.name;
        benchmark::RegisterBenchmark(
            ("PlanStep/example" + std::to_string(example) + "/" + planner + "/" + base).c_str(),
            BM_PlanStep, example, std::string(planner), std::string(base))
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark(
            ("WholeRun/example" + std::to_string(example) + "/" + planner + "/" + base).c_str(),
            BM_WholeRun, example, std::string(planner), std::string(base))
            ->Unit(benchmark::kMillisecond)
            ->Iterations(3);
      }
      benchmark::RegisterBenchmark(
          ("ControllerTorque/example" + std::to_string(example) + "/" + base).c_str(),
          BM_ControllerTorque, example, std::string(base))
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace basereact

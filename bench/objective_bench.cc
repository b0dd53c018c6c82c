// The cost of ONE objective evaluation of each optimizing planner, as a ratio to one RK4 mj_step
// of the same model measured in the same process (Google Benchmark).
//   build/bench/objective_bench
//   build/bench/objective_bench --benchmark_filter=Horizon
// Objective/<planner>/exampleK/<base>: each iteration times `kEvals` evaluations of the planner's
// objective and `kSteps` RK4 mj_steps (mj_copyModel of the run's model, integrator RK4, from the
// initial state), alternately. local: LocalPlanner::Objective at its first step's optimum (one
// coarse rollout of the step); global: GlobalPlanner::Objective without gradient near the
// start (one coarse rollout of the maneuver, eval_ticks ticks; a short search first to set it
// up); horizon: the first planning call's own per-evaluation clock (one coarse rollout of the
// whole maneuver from the cold start). Counters: eval_us, rk4_step_us, ratio = eval / step.
// The file uses only what the planners have offered since c89f0d7, so that the same benchmark
// measures a commit before the optimization layer.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "planners/global/global.h"
#include "planners/horizon/horizon.h"
#include "planners/local/local.h"
#include "sim/runner.h"

namespace basereact {
namespace {

constexpr int kSteps = 200;  // RK4 steps timed per iteration

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One RK4 mj_step of the run's model, from its initial state, timed over kSteps steps (s).
class Rk4Stepper {
 public:
  explicit Rk4Stepper(const PlannerSetup& setup) {
    model_ = mj_copyModel(nullptr, setup.model);
    model_->opt.integrator = mjINT_RK4;
    data_ = mj_makeData(model_);
    qpos0_ = setup.qpos0;
    qvel0_ = setup.qvel0;
  }
  ~Rk4Stepper() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  double TimeSteps() {
    mj_resetData(model_, data_);
    for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = qpos0_(i);
    for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = qvel0_(i);
    double t = Now();
    for (int k = 0; k < kSteps; ++k) mj_step(model_, data_);
    return (Now() - t) / kSteps;
  }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  Eigen::VectorXd qpos0_, qvel0_;
};

PlannerState InitialState(const PreparedRun& run) {
  PlannerState s;
  s.qpos = run.setup.planner.qpos0;
  s.qvel = run.setup.planner.qvel0;
  return s;
}

void Finish(benchmark::State& state, double eval_s, long evals, double step_s, long steps) {
  const double eval_us = 1e6 * eval_s / evals, step_us = 1e6 * step_s / steps;
  state.counters["eval_us"] = eval_us;
  state.counters["rk4_step_us"] = step_us;
  state.counters["ratio"] = eval_us / step_us;
}

void BM_Local(benchmark::State& state, int example, std::string base) {
  auto run = PrepareRun(
      LoadScenario("example" + std::to_string(example), {"planner=local", "base=" + base}));
  auto* planner = dynamic_cast<LocalPlanner*>(run->planner.get());
  Rk4Stepper stepper(run->setup.planner);
  planner->Reset(run->setup.planner);
  JointPlan plan;
  planner->Plan(InitialState(*run), &plan);
  std::vector<double> x(16, 0.1);  // the objective reads as many variables as it has
  double eval_s = 0, step_s = 0;
  long evals = 0, steps = 0;
  for (auto _ : state) {
    double t = Now();
    for (int i = 0; i < 20; ++i) benchmark::DoNotOptimize(planner->Objective(x.data(), nullptr));
    eval_s += Now() - t;
    evals += 20;
    step_s += stepper.TimeSteps() * kSteps;
    steps += kSteps;
  }
  Finish(state, eval_s, evals, step_s, steps);
}

void BM_Horizon(benchmark::State& state, int example, std::string base) {
  auto run = PrepareRun(
      LoadScenario("example" + std::to_string(example), {"planner=horizon", "base=" + base}));
  auto* planner = dynamic_cast<HorizonPlanner*>(run->planner.get());
  Rk4Stepper stepper(run->setup.planner);
  const PlannerState s = InitialState(*run);
  JointPlan plan;
  double eval_s = 0, step_s = 0;
  long evals = 0, steps = 0;
  for (auto _ : state) {
    planner->Reset(run->setup.planner);
    planner->Plan(s, &plan);
    eval_s += planner->total_eval_s();
    evals += planner->total_evals();
    step_s += stepper.TimeSteps() * kSteps;
    steps += kSteps;
  }
  Finish(state, eval_s, evals, step_s, steps);
}

void BM_Global(benchmark::State& state, int example, std::string base) {
  // a short search (loose tolerances, no warm start) sets up the objective; then y near 0
  auto run = PrepareRun(
      LoadScenario("example" + std::to_string(example),
                   {"planner=global", "base=" + base, "planners.global.warm_start=\"none\"",
                    "planners.global.ftol_rel=0.1", "planners.global.xtol_rel=0.1",
                    "planners.global.max_evals=100000000"}));
  auto* planner = dynamic_cast<GlobalPlanner*>(run->planner.get());
  Rk4Stepper stepper(run->setup.planner);
  planner->Reset(run->setup.planner);
  JointPlan plan;
  planner->Plan(InitialState(*run), &plan);
  std::vector<double> y(planner->result().variables, 1e-3);
  double eval_s = 0, step_s = 0;
  long evals = 0, steps = 0;
  for (auto _ : state) {
    double t = Now();
    for (int i = 0; i < 5; ++i) benchmark::DoNotOptimize(planner->Objective(y.data(), nullptr));
    eval_s += Now() - t;
    evals += 5;
    step_s += stepper.TimeSteps() * kSteps;
    steps += kSteps;
  }
  Finish(state, eval_s, evals, step_s, steps);
}

}  // namespace

// Explicit registration, called by bench_main.cc.
void RegisterBenchmarks() {
  for (int example : {1, 3, 5, 6}) {
    for (const char* base : {"mounted", "floating"}) {
      std::string name = "/example" + std::to_string(example) + "/" + base;
      benchmark::RegisterBenchmark(("Objective/local" + name).c_str(), BM_Local, example,
                                   std::string(base))
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5);
      benchmark::RegisterBenchmark(("Objective/horizon" + name).c_str(), BM_Horizon, example,
                                   std::string(base))
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
      benchmark::RegisterBenchmark(("Objective/global" + name).c_str(), BM_Global, example,
                                   std::string(base))
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5);
    }
  }
}

}  // namespace basereact

// Speed of planner `local` (Google Benchmark): one paper planner step, replayed on the states
// a real run planned from, in order, so that the warm starts are the ones the run sees.
//   build/local_bench
//   build/local_bench --benchmark_filter=example6
// Counters: evals_per_step (cost rollouts, finite differences included) and s_per_eval (wall
// time of the steps divided by their evaluations: an upper bound of one evaluation, since the
// step's execution rollout at the simulation tick is included). `unoptimized` on the same states
// shows what that execution rollout alone costs.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "sim/runner.h"

namespace basereact {
namespace {

// Wraps a planner and keeps the states it is asked to plan from.
class RecordingPlanner : public Planner {
 public:
  explicit RecordingPlanner(Planner* inner) : inner_(inner) {}
  void Reset(const PlannerSetup& setup) override { inner_->Reset(setup); }
  void Plan(const PlannerState& state, JointPlan* plan) override {
    states.push_back(state);
    inner_->Plan(state, plan);
  }
  std::vector<PlannerState> states;

 private:
  Planner* inner_;
};

std::unique_ptr<PreparedRun> Prepare(int example, const std::string& planner,
                                     const std::string& base,
                                     const std::vector<std::string>& settings) {
  std::vector<std::string> overrides = {"planner=" + planner, "base=" + base};
  for (const std::string& s : settings) overrides.push_back("planners." + planner + "." + s);
  return PrepareRun(LoadScenario("example" + std::to_string(example), overrides));
}

// One planning call per iteration, cycling in order through the states the run planned from
// (the planner is reset, untimed, at every wrap-around).
void BM_Step(benchmark::State& state, int example, std::string planner, std::string base,
             std::vector<std::string> settings) {
  auto run = Prepare(example, planner, base, settings);
  RecordingPlanner recorder(run->planner.get());
  RunResult result = Run(run->setup, recorder, {});
  if (!result.ok) {
    state.SkipWithError(result.reason.c_str());
    return;
  }
  const std::vector<PlannerState>& states = recorder.states;
  std::vector<std::string> names = run->planner->DiagnosticNames();
  int evals_column = -1;
  for (size_t c = 0; c < names.size(); ++c) {
    if (names[c] == "evals") evals_column = static_cast<int>(c);
  }

  run->planner->Reset(run->setup.planner);
  JointPlan plan;
  std::vector<double> diagnostics;
  size_t i = 0;
  double evals = 0, ticks = 0;
  for (auto _ : state) {
    run->planner->Plan(states[i], &plan);
    benchmark::DoNotOptimize(plan.end_time());
    ticks += plan.size();
    if (evals_column >= 0) {
      run->planner->Diagnostics(states[i].time, &diagnostics);
      evals += diagnostics[evals_column];
    }
    if (++i == states.size()) {
      i = 0;
      state.PauseTiming();
      run->planner->Reset(run->setup.planner);
      state.ResumeTiming();
    }
  }
  state.counters["ticks_per_step"] = benchmark::Counter(ticks, benchmark::Counter::kAvgIterations);
  state.counters["evals_per_step"] = benchmark::Counter(evals, benchmark::Counter::kAvgIterations);
  if (evals > 0) {
    state.counters["s_per_eval"] =
        benchmark::Counter(evals, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  }
}

}  // namespace

// Explicit registration, called by bench_main.cc.
void RegisterBenchmarks() {
  struct Variant {
    const char* label;
    std::string planner;
    std::vector<std::string> settings;
  };
  const std::vector<Variant> variants = {
      {"local", "local", {}},
      {"local_rest100", "local", {"rest_weight=100"}},
      {"local_1call", "local", {"max_evals=1"}},  // the fixed part: execution + 1 objective call
      {"unoptimized", "unoptimized", {}},
  };
  for (int example : {1, 3, 5, 6}) {
    for (const char* base : {"mounted", "floating"}) {
      for (const Variant& v : variants) {
        benchmark::RegisterBenchmark(
            ("Step/example" + std::to_string(example) + "/" + v.label + "/" + base).c_str(),
            BM_Step, example, v.planner, std::string(base), v.settings)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace basereact

// What realism costs the tick loop (docs/realism.md, "Under flight conditions"): a whole run of
// `unoptimized` (whose planning is negligible) under the ideal preset, under flight, and under
// flight without each expensive part, with the truth's and the nominal model's own mj_step as
// the yardstick. Compare the ratios within one invocation (2 noisy cores):
//   build/bench/realism_bench
// Counters: loop_us_per_tick (the run loop less planning, per control tick) and, for MjStep,
// us_per_step of mj_step on that run's truth model.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/model.h"
#include "sim/runner.h"

namespace basereact {
namespace {

std::unique_ptr<PreparedRun> Prepare(int example, const std::string& base,
                                     const std::vector<std::string>& realism) {
  std::vector<std::string> sets = {"planner=unoptimized", "base=" + base, "sim.hold=2"};
  sets.insert(sets.end(), realism.begin(), realism.end());
  return PrepareRun(LoadScenario("example" + std::to_string(example), sets));
}

// A whole run; the counter is the tick loop's time per tick (RunResult::loop_wall_s).
void BM_TickLoop(benchmark::State& state, int example, std::string base,
                 std::vector<std::string> realism) {
  auto run = Prepare(example, base, realism);
  double loop_s = 0;
  long ticks = 0;
  for (auto _ : state) {
    RunResult r = Run(run->setup, *run->planner, {});
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    loop_s += r.loop_wall_s;
    ticks += r.sim_steps;
  }
  state.counters["loop_us_per_tick"] = ticks ? 1e6 * loop_s / ticks : 0;
}

// mj_step of the run's truth model from its initial state, no control: MuJoCo's own cost.
void BM_MjStep(benchmark::State& state, int example, std::string base,
               std::vector<std::string> realism) {
  auto run = Prepare(example, base, realism);
  const mjModel* m = run->model.get();
  DataPtr d = MakeData(m);
  mju_copy(d->qpos, run->setup.qpos0.data(), m->nq);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.5;  // moving joints: friction slips
  long steps = 0;
  for (auto _ : state) {
    mj_step(m, d.get());
    ++steps;
  }
  benchmark::DoNotOptimize(d->qpos[0]);
}

}  // namespace

void RegisterBenchmarks() {
  const std::string flight = "realism.preset=\"flight\"";
  const std::vector<std::pair<std::string, std::vector<std::string>>> variants = {
      {"ideal", {}},
      {"flight", {flight}},
      {"flight_friction_mujoco", {flight, "realism.friction_solver=\"mujoco\""}},
      {"flight_no_friction", {flight, "realism.arm_motor.friction=0"}},
      {"flight_ideal_motors",
       {flight, "realism.arm_motor={limit=0,time_constant_s=0,friction=0,damping=0}"}},
  };
  for (int example : {1, 6}) {
    for (const char* base : {"mounted", "floating"}) {
      for (const auto& [name, sets] : variants) {
        const std::string suffix = "/example" + std::to_string(example) + "/" + base + "/" + name;
        benchmark::RegisterBenchmark(("TickLoop" + suffix).c_str(), BM_TickLoop, example,
                                     std::string(base), sets)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(5);
        benchmark::RegisterBenchmark(("MjStep" + suffix).c_str(), BM_MjStep, example,
                                     std::string(base), sets)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace basereact

// The planning cost in mj_steps (RunResult::mj_step_us, plan_cost_steps_per_tick,
// loop_cost_steps; docs/planning-cost.md): the fields exist and are sane, and a planner made k
// mj_steps slower per tick reports a plan cost about k higher. Only ratios measured within this
// process are compared: no timed assertions. The counted work (plan_rollout_ticks_per_tick) is
// exact: checked against planners whose rollout ticks are known.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <string>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "model/model.h"
#include "model/planner.h"
#include "sim/runner.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

// Holds the arm where it is, one tick per plan (so Plan runs every tick), and steps `model`
// `extra_steps` times on its own scratch data per call: a planner k mj_steps slower per tick.
class SteppingHoldPlanner : public Planner {
 public:
  SteppingHoldPlanner(const mjModel* model, int extra_steps)
      : model_(model), extra_steps_(extra_steps) {}
  void Reset(const PlannerSetup& setup) override {
    setup_ = setup;
    start_ = MakeData(model_);
    scratch_ = MakeData(model_);
    mj_forward(model_, start_.get());
  }
  void Plan(const PlannerState& state, JointPlan* plan) override {
    mj_copyData(scratch_.get(), model_, start_.get());  // the same work in every call
    for (int i = 0; i < extra_steps_; ++i) mj_step(model_, scratch_.get());
    const int n = setup_.arm->n();
    Eigen::VectorXd q(n), zero = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) q(i) = state.qpos(setup_.arm->qpos[i]);
    plan->Reset(state.time, setup_.sim_dt, n);
    plan->Append(q, zero, zero);
  }

 private:
  const mjModel* model_;
  const int extra_steps_;
  PlannerSetup setup_;
  DataPtr start_, scratch_;
};

class PlanningCostTest : public MujocoTest {};

TEST_F(PlanningCostTest, SummaryHasPositiveFiniteCosts) {
  auto run = PrepareRun(LoadScenario("example2"));
  SteppingHoldPlanner planner(run->setup.model, 0);
  SummaryStats stats;
  RunResult result = basereact::Run(run->setup, planner, {&stats});
  ASSERT_TRUE(result.ok) << result.reason;
  const nlohmann::json j = stats.ToJson();
  for (const char* key : {"mj_step_us", "plan_cost_steps_per_tick", "loop_cost_steps"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    const double v = j[key].get<double>();
    EXPECT_TRUE(std::isfinite(v)) << key;
    EXPECT_GT(v, 0) << key;
  }
  EXPECT_DOUBLE_EQ(j["mj_step_us"].get<double>(), result.mj_step_us);
  EXPECT_GT(result.ticks, 0);
}

// k extra mj_steps of the same model per Plan call add k * plan_calls / maneuver ticks to the
// plan cost. Tolerance: within a factor 0.6-1.6 of that. The two runs share the process, but
// the machine is loaded (2 cores shared with other jobs) and the planner's 20-step bursts and
// the calibration's 100-step batches differ in cache warmth; measured growth / expected: 0.88-1.04
// over six runs on the loaded machine (CPU time).
TEST_F(PlanningCostTest, PlanCostGrowsWithExtraStepsPerTick) {
  auto run = PrepareRun(LoadScenario("example2"));
  constexpr int kExtra = 20;
  SteppingHoldPlanner bare(run->setup.model, 0), slow(run->setup.model, kExtra);
  RunResult r0 = basereact::Run(run->setup, bare, {});
  RunResult rk = basereact::Run(run->setup, slow, {});
  ASSERT_TRUE(r0.ok) << r0.reason;
  ASSERT_TRUE(rk.ok) << rk.reason;
  const PlannerSetup& ps = run->setup.planner;
  const double maneuver_ticks = std::round(ps.path->duration() / ps.sim_dt);
  const double expected = kExtra * rk.plan_calls / maneuver_ticks;
  const double growth = rk.plan_cost_steps_per_tick - r0.plan_cost_steps_per_tick;
  RecordProperty("growth_over_expected", std::to_string(growth / expected));  // in --gtest_output
  EXPECT_GT(growth, 0.6 * expected)
      << r0.plan_cost_steps_per_tick << " -> " << rk.plan_cost_steps_per_tick;
  EXPECT_LT(growth, 1.6 * expected)
      << r0.plan_cost_steps_per_tick << " -> " << rk.plan_cost_steps_per_tick;
}

// The rollout ticks of planning per maneuver tick, counted: none for a planner without a rollout;
// exactly one per control tick for `rns` (it plans every tick, one point each, ticks 0..T); for
// `horizon`, fewer with its Broyden updates than with the Jacobian evaluated every iteration (the
// count is the same from run to run, unlike the times).
TEST_F(PlanningCostTest, RolloutTicksAreCounted) {
  auto hold = PrepareRun(LoadScenario("example2"));
  SteppingHoldPlanner planner(hold->setup.model, 0);
  const RunResult none = basereact::Run(hold->setup, planner, {});
  ASSERT_TRUE(none.ok) << none.reason;
  EXPECT_EQ(none.plan_rollout_ticks_per_tick, 0);

  auto rns = PrepareRun(LoadScenario("example2", {"planner=rns"}));
  SummaryStats stats;
  const RunResult r = basereact::Run(rns->setup, *rns->planner, {&stats});
  ASSERT_TRUE(r.ok) << r.reason;
  const double maneuver_ticks =
      std::round(rns->setup.planner.path->duration() / rns->setup.planner.sim_dt);
  EXPECT_EQ(r.plan_calls, r.ticks);
  EXPECT_DOUBLE_EQ(r.plan_rollout_ticks_per_tick * maneuver_ticks, r.ticks);
  EXPECT_DOUBLE_EQ(stats.ToJson()["plan_rollout_ticks_per_tick"].get<double>(),
                   r.plan_rollout_ticks_per_tick);

  auto counted = [](const std::string& broyden) {
    auto run = PrepareRun(LoadScenario(
        "example1", {"planner=horizon", "planners.horizon.broyden_updates=" + broyden}));
    const RunResult result = basereact::Run(run->setup, *run->planner, {});
    EXPECT_TRUE(result.ok) << result.reason;
    return result.plan_rollout_ticks_per_tick;
  };
  const double every = counted("0"), broyden = counted("3");
  EXPECT_LT(broyden, every);
  EXPECT_EQ(counted("3"), broyden);  // counted, not timed: the same in every run
}

}  // namespace
}  // namespace basereact

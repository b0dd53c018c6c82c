// Planner `horizon`: it beats both baselines on the integral of G, follows the path and brings
// the arm to rest on every example and base, predicts what the simulation measures, and takes
// its settings strictly.
#include "planners/horizon/horizon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "sim/runner.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

struct Outcome {
  RunResult result;
  double cost_integral = 0, max_path_err = 0, max_ori_err = 0, final_joint_speed = 0;
};

// Runs a scenario with overrides (e.g. "planner=horizon", "base=floating").
Outcome RunScenario(const std::string& example, const std::vector<std::string>& overrides,
                    const std::vector<RunObserver*>& extra = {}) {
  auto run = PrepareRun(LoadScenario(example, overrides));
  SummaryStats stats;
  std::vector<RunObserver*> observers = {&stats};
  observers.insert(observers.end(), extra.begin(), extra.end());
  Outcome out;
  out.result = basereact::Run(run->setup, *run->planner, observers);
  out.cost_integral = stats.cost_integral();
  out.max_path_err = stats.max_path_err();
  out.max_ori_err = stats.max_ori_err();
  out.final_joint_speed = stats.final_joint_speed();
  return out;
}

// The planner's diagnostics at the first sample of every plan (planning instants).
class DiagnosticsRecorder : public RunObserver {
 public:
  void OnStart(const RunInfo& info) override { names = info.diagnostic_names; }
  void OnSample(const Sample& s) override {
    if (s.t == 0 || s.step_end > 0) values.push_back(s.diagnostics);
  }
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // nlopt_status, evals, horizon_cost
};

// ---- against the baselines ------------------------------------------------------------------

class HorizonBeatsBaselinesTest : public MujocoTest, public ::testing::WithParamInterface<int> {};

// The claim: a lower integral of G than both baselines on examples 1-5, mounted.
TEST_P(HorizonBeatsBaselinesTest, LowerCostIntegral) {
  const std::string example = "example" + std::to_string(GetParam());
  Outcome horizon = RunScenario(example, {"planner=horizon"});
  Outcome unoptimized = RunScenario(example, {"planner=unoptimized"});
  Outcome pseudoinverse = RunScenario(example, {"planner=pseudoinverse"});
  ASSERT_TRUE(horizon.result.ok) << horizon.result.reason;
  ASSERT_TRUE(unoptimized.result.ok) << unoptimized.result.reason;
  ASSERT_TRUE(pseudoinverse.result.ok) << pseudoinverse.result.reason;
  EXPECT_LT(horizon.cost_integral, std::min(unoptimized.cost_integral, pseudoinverse.cost_integral))
      << "horizon " << horizon.cost_integral << ", unoptimized " << unoptimized.cost_integral
      << ", pseudoinverse " << pseudoinverse.cost_integral;
}

INSTANTIATE_TEST_SUITE_P(Examples, HorizonBeatsBaselinesTest, ::testing::Range(1, 6),
                         [](const auto& info) { return "example" + std::to_string(info.param); });

// ---- every example and base -----------------------------------------------------------------

using Case = std::tuple<int, std::string>;  // example, base

class HorizonRunTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

// Follows the path closed-loop and ends with the arm at rest; every search succeeds.
TEST_P(HorizonRunTest, TracksPathAndEndsAtRest) {
  auto [k, base] = GetParam();
  DiagnosticsRecorder diagnostics;
  Outcome out = RunScenario("example" + std::to_string(k), {"planner=horizon", "base=" + base},
                            {&diagnostics});
  ASSERT_TRUE(out.result.ok) << out.result.reason;
  EXPECT_LE(out.max_path_err, 1e-3);
  EXPECT_LE(out.max_ori_err, 1e-3);
  EXPECT_LT(out.final_joint_speed, 0.05);
  ASSERT_EQ(diagnostics.names, (std::vector<std::string>{"nlopt_status", "evals", "horizon_cost"}));
  ASSERT_GE(diagnostics.values.size(), 20u);
  for (size_t i = 0; i + 1 < diagnostics.values.size(); ++i) {  // the last: hold at T, no search
    const std::vector<double>& v = diagnostics.values[i];
    EXPECT_GT(v[0], 0) << "search " << i << " failed with NLopt status " << v[0];
    EXPECT_GE(v[1], 1);
    EXPECT_GT(v[2], 0);
  }
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (int k = 1; k <= 6; ++k) {
    for (const char* base : {"mounted", "floating"}) cases.emplace_back(k, base);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Examples, HorizonRunTest, ::testing::ValuesIn(AllCases()),
                         [](const auto& info) {
                           return "example" + std::to_string(std::get<0>(info.param)) + "_" +
                                  std::get<1>(info.param);
                         });

// ---- the model and the search ----------------------------------------------------------------

class HorizonTest : public MujocoTest {};

// The first search predicts the whole maneuver's integral of G; the simulation, replanning at
// every step, measures at most that (the rollouts model the run), and not wildly less.
TEST_F(HorizonTest, PredictsTheMeasuredCost) {
  for (const char* example : {"example1", "example4"}) {
    DiagnosticsRecorder diagnostics;
    Outcome out = RunScenario(example, {"planner=horizon"}, {&diagnostics});
    ASSERT_TRUE(out.result.ok) << out.result.reason;
    ASSERT_FALSE(diagnostics.values.empty());
    double predicted = diagnostics.values[0][2];
    EXPECT_LT(out.cost_integral, 1.02 * predicted) << example;
    EXPECT_GT(out.cost_integral, 0.8 * predicted) << example;
    // the predicted rest of the maneuver shrinks as the maneuver goes on
    EXPECT_LT(diagnostics.values[diagnostics.values.size() - 2][2], 0.2 * predicted) << example;
  }
}

// An NLopt algorithm instead of the default Levenberg-Marquardt: also beats the baselines
// (example 1: unoptimized 119.2, pseudoinverse 123.9) and stays within the evaluation budget.
TEST_F(HorizonTest, WithNlopt) {
  for (const char* algorithm : {"LN_BOBYQA", "LD_LBFGS"}) {
    DiagnosticsRecorder diagnostics;
    Outcome out =
        RunScenario("example1",
                    {"planner=horizon", std::string("planners.horizon.algorithm=") + algorithm,
                     "planners.horizon.max_evals=60", "planners.horizon.first_max_evals=150"},
                    {&diagnostics});
    ASSERT_TRUE(out.result.ok) << out.result.reason;
    EXPECT_LT(out.cost_integral, 110) << algorithm;
    EXPECT_LT(out.final_joint_speed, 0.05) << algorithm;
    for (size_t i = 0; i + 1 < diagnostics.values.size(); ++i) {
      EXPECT_GT(diagnostics.values[i][0], 0) << algorithm << " search " << i;
      EXPECT_LE(diagnostics.values[i][1], i == 0 ? 150 : 60) << algorithm << " search " << i;
    }
  }
}

// ---- settings ---------------------------------------------------------------------------------

// A finite look-ahead plans a shorter horizon (a smaller predicted integral at the start) and
// still follows the path and ends at rest.
TEST_F(HorizonTest, FiniteLookAhead) {
  DiagnosticsRecorder full, finite;
  Outcome a = RunScenario("example3", {"planner=horizon"}, {&full});
  Outcome b =
      RunScenario("example3", {"planner=horizon", "planners.horizon.horizon_steps=5"}, {&finite});
  ASSERT_TRUE(a.result.ok) << a.result.reason;
  ASSERT_TRUE(b.result.ok) << b.result.reason;
  EXPECT_LE(b.max_path_err, 1e-3);
  EXPECT_LT(b.final_joint_speed, 0.05);
  ASSERT_FALSE(full.values.empty());
  ASSERT_FALSE(finite.values.empty());
  // the first 5 of 20 steps: the acceleration peak near the end lies beyond the horizon
  EXPECT_LT(finite.values[0][2], 0.5 * full.values[0][2]);
  EXPECT_GT(b.cost_integral, a.cost_integral);  // seeing less of the maneuver costs reaction
}

// With `continuous`, the redundant joint's acceleration does not jump where a plan starts; by
// default it may (the search picks each step's acceleration afresh).
TEST_F(HorizonTest, ContinuousAcceleration) {
  // largest change of the measured qdd of joint 2 (example 1's redundant joint) across a tick
  class Jumps : public RunObserver {
   public:
    void OnSample(const Sample& s) override {
      if (have_) max_jump = std::max(max_jump, std::abs(s.qdd(1) - last_));
      last_ = s.qdd(1);
      have_ = true;
    }
    double max_jump = 0;

   private:
    double last_ = 0;
    bool have_ = false;
  };
  Jumps free_start, continuous;
  Outcome a = RunScenario("example1", {"planner=horizon"}, {&free_start});
  Outcome b = RunScenario("example1", {"planner=horizon", "planners.horizon.continuous=true"},
                          {&continuous});
  ASSERT_TRUE(a.result.ok) << a.result.reason;
  ASSERT_TRUE(b.result.ok) << b.result.reason;
  EXPECT_LE(b.max_path_err, 1e-3);
  EXPECT_LT(b.final_joint_speed, 0.05);
  EXPECT_LT(b.cost_integral, 119.2);  // still below both baselines (docs/results.md)
  EXPECT_LT(continuous.max_jump, 0.5 * free_start.max_jump)
      << "continuous " << continuous.max_jump << ", free " << free_start.max_jump << " rad/s^2";
}

// Pinning the redundant joint: example 1 chooses joint 2 by itself; joint 3 also works.
TEST_F(HorizonTest, PinnedRedundantJoint) {
  auto automatic = PrepareRun(LoadScenario("example1", {"planner=horizon"}));
  automatic->planner->Reset(automatic->setup.planner);
  auto* planner = dynamic_cast<HorizonPlanner*>(automatic->planner.get());
  ASSERT_NE(planner, nullptr);
  EXPECT_EQ(planner->partition().redundant, std::vector<int>{1});

  auto pinned =
      PrepareRun(LoadScenario("example1", {"planner=horizon", "planners.horizon.redundant=[3]"}));
  SummaryStats stats;
  RunResult result = basereact::Run(pinned->setup, *pinned->planner, {&stats});
  ASSERT_TRUE(result.ok) << result.reason;
  auto* p = dynamic_cast<HorizonPlanner*>(pinned->planner.get());
  EXPECT_EQ(p->partition().redundant, std::vector<int>{2});
  EXPECT_EQ(p->partition().nonredundant, (std::vector<int>{0, 1}));
  EXPECT_LE(stats.max_path_err(), 1e-3);
  EXPECT_LT(stats.final_joint_speed(), 0.05);
  EXPECT_LT(stats.cost_integral(), 119.2);  // still below both baselines (docs/results.md)
}

// Under flight, a warm start that fails from the sensed state (its rollout loses the path near
// example 6's singular end) restarts cold: before, the planner kept the failed profile for the
// rest of the run and diverged (seed 3: at t = 1.852 s; seeds 4, 7, 12, 13 and 18 too).
TEST_F(HorizonTest, AFailedWarmStartRestartsCold) {
  for (const char* seed : {"3", "13"}) {
    auto run = PrepareRun(
        LoadScenario("example6", {"planner=horizon", "base=floating", "realism.preset=\"flight\"",
                                  std::string("realism.seed=") + seed}));
    SummaryStats stats;
    RunResult result = basereact::Run(run->setup, *run->planner, {&stats});
    ASSERT_TRUE(result.ok) << "seed " << seed << ": " << result.reason;
    EXPECT_LT(stats.cost_integral(), 2 * 45.86) << seed;  // ideal 45.86 (docs/results.md)
  }
}

// Unknown keys and bad values are input errors, at load (settings) or at Reset (model fit).
TEST(HorizonSettingsTest, RejectsBadInput) {
  for (const char* bad :
       {"planners.horizon.bogus=1", "planners.horizon.knots=2", "planners.horizon.knots=\"six\"",
        "planners.horizon.knots=1.5", "planners.horizon.eval_substeps=0",
        "planners.horizon.horizon_steps=-1", "planners.horizon.max_evals=0",
        "planners.horizon.first_max_evals=0", "planners.horizon.xtol_rel=0",
        "planners.horizon.ftol_rel=-1", "planners.horizon.accel_bound=1",
        "planners.horizon.fd_step=0", "planners.horizon.algorithm=\"LN_FOO\"",
        "planners.horizon.algorithm=3", "planners.horizon.accel_weight=-0.1",
        "planners.horizon.continuous=1", "planners.horizon.redundant=[1.5]"}) {
    EXPECT_THROW(PrepareRun(LoadScenario("example1", {"planner=horizon", bad})), InputError) << bad;
  }
  // settings that parse but do not fit the model: Reset rejects them (and so does Run)
  for (auto [example, bad] : std::vector<std::pair<const char*, const char*>>{
           {"example1", "planners.horizon.redundant=[4]"},     // no joint 4
           {"example1", "planners.horizon.redundant=[1, 2]"},  // redundancy is 1
           {"example3", "planners.horizon.redundant=[2, 2]"},  // twice
           {"example2", "planners.horizon.redundant=[1]"}}) {  // joint 1 is locked
    auto run = PrepareRun(LoadScenario(example, {"planner=horizon", bad}));
    EXPECT_THROW(run->planner->Reset(run->setup.planner), InputError) << example << " " << bad;
    EXPECT_THROW(basereact::Run(run->setup, *run->planner, {}), InputError)
        << example << " " << bad;
  }
  // the defaults parse and are reported
  auto run = PrepareRun(LoadScenario("example3", {"planner=horizon"}));
  run->planner->Reset(run->setup.planner);
  auto info = run->planner->Info();
  auto find = [&](const std::string& key) {
    for (const auto& [k, v] : info) {
      if (k == key) return v;
    }
    return std::string("<missing>");
  };
  EXPECT_EQ(find("algorithm"), "LM");
  EXPECT_EQ(find("knots"), "6");
  EXPECT_EQ(find("accel_weight"), "0.05");
  EXPECT_EQ(find("redundant_joints"), "[2, 4]");
}

}  // namespace
}  // namespace basereact

// Planner `rns`: the short-sighted pure instantaneous optimum (damping = 0) and its
// stabilized default, measured on the paper's examples.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "sim/runner.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

struct Outcome {
  bool ok;
  double cost_integral, final_joint_speed, max_path_err;
};

Outcome RunOnce(const std::string& example, const std::vector<std::string>& overrides) {
  auto run = PrepareRun(LoadScenario(example, overrides));
  SummaryStats stats;
  RunResult r = basereact::Run(run->setup, *run->planner, {&stats});
  return {r.ok, stats.cost_integral(), stats.final_joint_speed(), stats.max_path_err()};
}

// The trap: on examples 1-5 (mounted) the pure optimum ends at least one maneuver with a larger
// integral of G than the pseudo-inverse and the arm still moving fast; the stabilized default
// ends every one at rest on the path.
TEST(RnsTest, PureOptimumIsShortSightedAndTheDefaultFixesIt) {
  int worse_than_pinv = 0;
  for (int k = 1; k <= 5; ++k) {
    std::string example = "example" + std::to_string(k);
    Outcome pinv = RunOnce(example, {"planner=pseudoinverse"});
    Outcome pure = RunOnce(example, {"planner=rns", "planners.rns.damping=0"});
    Outcome fixed = RunOnce(example, {"planner=rns"});
    std::cout << example << ": pseudoinverse " << pinv.cost_integral << ", pure rns "
              << pure.cost_integral << " (final |qd| " << pure.final_joint_speed << ", path err "
              << pure.max_path_err << "), rns " << fixed.cost_integral << " (final |qd| "
              << fixed.final_joint_speed << ")\n";
    ASSERT_TRUE(pinv.ok && fixed.ok);
    if (!pure.ok || pure.cost_integral > pinv.cost_integral) ++worse_than_pinv;
    EXPECT_LT(fixed.max_path_err, 1e-3) << example;
    EXPECT_LT(fixed.final_joint_speed, 0.05) << example;
    if (pure.ok) {
      EXPECT_GT(pure.final_joint_speed, 10 * fixed.final_joint_speed) << example;
    }
  }
  EXPECT_GE(worse_than_pinv, 1);
}

// On a mounted base with enough redundancy the optimum is reactionless at the start: example 3
// (two redundant joints, three reaction components in the plane) holds G far below the
// pseudo-inverse's in the first planner step.
TEST(RnsTest, ReducesEarlyReactionOnExample3) {
  auto first_step_cost = [](const std::string& planner) {
    auto run = PrepareRun(LoadScenario("example3", {"planner=" + planner, "sim.hold=0"}));
    struct FirstStep : RunObserver {
      double sum = 0, end = 0;
      void OnSample(const Sample& s) override {
        if (s.t <= end) sum += s.cost;
      }
    } obs;
    obs.end = run->path->duration() / run->scenario.plan_steps;
    basereact::Run(run->setup, *run->planner, {&obs});
    return obs.sum;
  };
  EXPECT_LT(first_step_cost("rns"), 0.5 * first_step_cost("pseudoinverse"));
}

}  // namespace
}  // namespace basereact

// ComputeReactionModel's after_drift (src/model/reaction_model.h): on a mounted base, w0 read from
// the drift's force recursion equals, bit for bit, the one from mj_sensorAcc at qacc = 0.

#include <gtest/gtest.h>

#include <string>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/reaction_model.h"
#include "model/rollout.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

class ReactionDriftTest : public MujocoTest {};

TEST_F(ReactionDriftTest, MountedW0FromTheDriftIsTheSensorsBitForBit) {
  for (const std::string example : {"example3", "example6"}) {
    auto run = PrepareRun(LoadScenario(example, {"planner=rns", "base=mounted"}));
    const PlannerSetup& setup = run->setup.planner;
    const ArmIndex& arm = *setup.arm;
    ASSERT_FALSE(arm.floating);
    KinematicRollout rollout(setup);
    rollout.set_drift_forces(true);  // the drift's forces stay in the scratch data
    Eigen::VectorXd qpos = setup.qpos0, qvel = setup.qvel0;
    for (int i = 0; i < arm.n(); ++i) {  // a moving state: Coriolis terms in the recursion
      qpos(arm.qpos[i]) += 0.1 * (i + 1);
      qvel(arm.dofs[i]) = 0.3 * (i + 1);
    }
    const RolloutPoint p = rollout.Evaluate(0.5, qpos, qvel);
    ReactionModel fast =
        ComputeReactionModel(setup.model, rollout.scratch(), arm, p.coupling, true);
    rollout.Evaluate(0.5, qpos, qvel);
    ReactionModel slow =
        ComputeReactionModel(setup.model, rollout.scratch(), arm, p.coupling, false);
    // tolerance zero: the same recursion's numbers through the same transform
    ASSERT_GT(slow.w0.norm(), 0) << example;
    for (int k = 0; k < 6; ++k) EXPECT_EQ(fast.w0(k), slow.w0(k)) << example << " w0 " << k;
    EXPECT_TRUE(fast.B == slow.B) << example;
  }
}

}  // namespace
}  // namespace basereact

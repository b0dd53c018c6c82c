// The joints' friction at the RK4 stages (realism/friction.h) and the RK4 step it runs in
// (sim/integration.h), each checked against MuJoCo's own: the step against mj_RungeKutta, the
// friction solve against MuJoCo's constraint solver on the same state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/model.h"
#include "realism/friction.h"
#include "realism/random.h"
#include "sim/integration.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

class FrictionTest : public MujocoTest {
 protected:
  // The flight preset's truth model of example 1 on a base: joint friction, damping, filtered
  // motors, RK4.
  static ModelPtr FlightTruth(const std::string& base) {
    std::unique_ptr<PreparedRun> run = PrepareRun(
        LoadScenario("example1", {"realism.preset=\"flight\"", "base=\"" + base + "\""}));
    return CopyModel(run->model.get());
  }

  // A state of the arm with some joints slipping fast and some nearly stuck, motors pushing.
  static void RandomState(const mjModel* m, mjData* d, Rng* random) {
    mj_resetData(m, d);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] == mjJNT_HINGE) d->qpos[m->jnt_qposadr[j]] = 3 * random->Uniform() - 1.5;
    }
    for (int v = 0; v < m->nv; ++v) {
      d->qvel[v] = random->Normal() * (random->Uniform() < 0.5 ? 1e-4 : 0.5);
    }
    for (int a = 0; a < m->na; ++a) d->act[a] = 10 * random->Normal();
    for (int u = 0; u < m->nu; ++u) d->ctrl[u] = 10 * random->Normal();
  }
};

bool SameState(const mjModel* m, const mjData* a, const mjData* b) {
  return a->time == b->time && std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * m->nq) == 0 &&
         std::memcmp(a->qvel, b->qvel, sizeof(mjtNum) * m->nv) == 0 &&
         std::memcmp(a->act, b->act, sizeof(mjtNum) * m->na) == 0 &&
         std::memcmp(a->qacc, b->qacc, sizeof(mjtNum) * m->nv) == 0;
}

// RungeKutta4 with nothing to correct is mj_RungeKutta(m, d, 4), bit for bit, step after step:
// on both bases (the floating one integrates a quaternion), friction and filtered motors included.
TEST_F(FrictionTest, RungeKutta4IsMujocosStepBitForBit) {
  for (const char* base : {"mounted", "floating"}) {
    ModelPtr m = FlightTruth(base);
    DataPtr a = MakeData(m.get()), b = MakeData(m.get());
    Rng random(7, "state");
    RandomState(m.get(), a.get(), &random);
    mj_copyData(b.get(), m.get(), a.get());
    RungeKuttaScratch scratch;
    const auto nothing = [](const mjModel*, mjData*) { return true; };
    for (int k = 0; k < 500; ++k) {
      mj_forward(m.get(), a.get());
      mj_RungeKutta(m.get(), a.get(), 4);
      mj_forward(m.get(), b.get());
      ASSERT_TRUE(RungeKutta4(m.get(), b.get(), nothing, &scratch));
      ASSERT_TRUE(SameState(m.get(), a.get(), b.get())) << base << ", step " << k;
    }
  }
}

// A declined stage leaves the state the step started from.
TEST_F(FrictionTest, ADeclinedStepRestoresItsStart) {
  ModelPtr m = FlightTruth("mounted");
  DataPtr d = MakeData(m.get()), start = MakeData(m.get());
  Rng random(3, "state");
  RandomState(m.get(), d.get(), &random);
  mj_forward(m.get(), d.get());
  mj_copyData(start.get(), m.get(), d.get());
  RungeKuttaScratch scratch;
  int stages = 0;
  const auto decline_third = [&stages](const mjModel*, mjData*) { return ++stages < 3; };
  EXPECT_FALSE(RungeKutta4(m.get(), d.get(), decline_third, &scratch));
  EXPECT_EQ(stages, 3);
  EXPECT_TRUE(SameState(m.get(), d.get(), start.get()));
  EXPECT_EQ(std::memcmp(d->qacc_warmstart, start->qacc_warmstart, sizeof(mjtNum) * m->nv), 0);
}

// The friction twin: at 200 random states per base, the rows read once at rest (Init), a forward
// pass without frictionloss corrected by StageFriction gives MuJoCo's forward pass with it, to
// rounding (1e-9 of each quantity's scale; measured ~1e-15): the acceleration, the rows' forces
// and, through Forward, every sensor (the mount's force/torque sensors read the constraint's
// effect) and the constraint's generalized force. Both stuck and slipping joints occur (forces
// inside the box and at its bound).
TEST_F(FrictionTest, TheStageSolveIsMujocosConstraintSolve) {
  for (const char* base : {"mounted", "floating"}) {
    ModelPtr m = FlightTruth(base);
    ASSERT_TRUE(StageFriction::Applies(m.get()));
    ModelPtr stage = CopyModel(m.get());
    stage->opt.disableflags |= mjDSBL_FRICTIONLOSS;
    DataPtr d = MakeData(m.get());
    Rng random(11, "state");
    StageFriction friction;
    DataPtr scratch = MakeData(m.get());
    ASSERT_TRUE(friction.Init(m.get(), scratch.get()));
    int inside = 0, at_bound = 0;
    const auto max_abs_diff = [](const mjtNum* a, const std::vector<mjtNum>& b, double* scale) {
      double error = 0;
      for (size_t i = 0; i < b.size(); ++i) {
        *scale = std::max(*scale, std::abs(b[i]));
        error = std::max(error, std::abs(a[i] - b[i]));
      }
      return error;
    };
    for (int trial = 0; trial < 200; ++trial) {
      RandomState(m.get(), d.get(), &random);
      mj_forward(m.get(), d.get());  // MuJoCo's solve, the reference
      const std::vector<mjtNum> qacc(d->qacc, d->qacc + m->nv);
      const std::vector<mjtNum> force(d->efc_force, d->efc_force + d->nefc);
      const std::vector<mjtNum> sensors(d->sensordata, d->sensordata + m->nsensordata);
      const std::vector<mjtNum> qfrc(d->qfrc_constraint, d->qfrc_constraint + m->nv);
      ASSERT_EQ(d->nefc, static_cast<int>(friction.force().size()));
      // a stage: the forward pass without friction, corrected (warm start: the previous trial's)
      mj_forwardSkip(stage.get(), d.get(), mjSTAGE_NONE, 1);
      ASSERT_TRUE(friction.Correct(stage.get(), d.get())) << base << ", trial " << trial;
      double scale = 0, error = max_abs_diff(d->qacc, qacc, &scale);
      EXPECT_LE(error, 1e-9 * scale) << base << ", trial " << trial;
      for (size_t i = 0; i < force.size(); ++i) {
        EXPECT_NEAR(friction.force()[i], force[i], 1e-9 * m->dof_frictionloss[d->efc_id[i]]);
        const bool bound = std::abs(std::abs(force[i]) - m->dof_frictionloss[d->efc_id[i]]) < 1e-12;
        (bound ? at_bound : inside) += 1;
      }
      // a tick: the whole forward pass, sensors included
      ASSERT_TRUE(friction.Forward(stage.get(), d.get()));
      scale = 0;
      error = max_abs_diff(d->sensordata, sensors, &scale);
      EXPECT_LE(error, 1e-9 * scale) << base << ", trial " << trial;
      scale = 0;
      error = max_abs_diff(d->qacc, qacc, &scale);
      EXPECT_LE(error, 1e-9 * scale) << base << ", trial " << trial;
      scale = 0;
      error = max_abs_diff(d->qfrc_constraint, qfrc, &scale);
      EXPECT_LE(error, 1e-9 * scale) << base << ", trial " << trial;
    }
    EXPECT_GT(inside, 100) << base;
    EXPECT_GT(at_bound, 100) << base;
  }
}

// What StageFriction does not solve it declines: a pass with another constraint row (a joint at
// its limit) when reading, and a stage pass with rows of its own when correcting.
TEST_F(FrictionTest, OtherConstraintsAreDeclined) {
  ModelPtr m = LoadModelFromString(R"(
    <mujoco>
      <option integrator="RK4" gravity="0 0 0"/>
      <worldbody>
        <body>
          <joint name="j" type="hinge" axis="0 0 1" limited="true" range="-0.5 0.5"
                 frictionloss="1"/>
          <geom type="capsule" size="0.05" fromto="0 0 0 0.5 0 0" mass="1"/>
        </body>
      </worldbody>
    </mujoco>)");
  ASSERT_TRUE(StageFriction::Applies(m.get()));
  DataPtr d = MakeData(m.get());
  StageFriction friction;
  mj_forward(m.get(), d.get());
  EXPECT_TRUE(friction.Read(m.get(), d.get()));  // inside the range: friction alone
  d->qpos[0] = 0.6;                              // beyond the limit
  mj_forward(m.get(), d.get());
  EXPECT_FALSE(friction.Read(m.get(), d.get()));
  ModelPtr stage = CopyModel(m.get());
  stage->opt.disableflags |= mjDSBL_FRICTIONLOSS;
  mj_forward(stage.get(), d.get());  // the limit row is still there
  EXPECT_FALSE(friction.Correct(stage.get(), d.get()));
}

// Where StageFriction does not apply, the run keeps MuJoCo's solve: a tendon's friction, an
// integrator other than RK4, friction disabled, or no friction at all.
TEST_F(FrictionTest, ItAppliesToDofFrictionUnderRk4Only) {
  const auto model = [](const std::string& option, const std::string& joint,
                        const std::string& tendon) {
    return LoadModelFromString(R"(<mujoco><option )" + option + R"(/><worldbody><body>
        <joint name="j" type="hinge" axis="0 0 1" )" +
                               joint + R"(/>
        <geom type="capsule" size="0.05" fromto="0 0 0 0.5 0 0" mass="1"/>
        <site name="s" pos="0.5 0 0"/></body></worldbody>
        <tendon><fixed name="t" )" +
                               tendon + R"(><joint joint="j" coef="1"/></fixed></tendon>
      </mujoco>)");
  };
  EXPECT_TRUE(StageFriction::Applies(model("integrator=\"RK4\"", "frictionloss=\"1\"", "").get()));
  EXPECT_FALSE(StageFriction::Applies(
      model("integrator=\"RK4\"", "frictionloss=\"1\"", "frictionloss=\"1\"").get()));
  EXPECT_FALSE(
      StageFriction::Applies(model("integrator=\"Euler\"", "frictionloss=\"1\"", "").get()));
  ModelPtr disabled = model("integrator=\"RK4\"", "frictionloss=\"1\"", "");
  disabled->opt.disableflags |= mjDSBL_FRICTIONLOSS;
  EXPECT_FALSE(StageFriction::Applies(disabled.get()));
  EXPECT_FALSE(StageFriction::Applies(model("integrator=\"RK4\"", "", "").get()));
}

}  // namespace
}  // namespace basereact

// Realism (realism/realism.h) in whole runs: the ideal case stays the ideal run, seeds, and each
// imperfection acting where it should. The mechanisms' own tests: inertia_test, sensors_test,
// actuation_test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/model.h"
#include "realism/inertia.h"
#include "realism/realism.h"
#include "sim/runner.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

// What a test needs of every sample.
struct Row {
  double t = 0;
  Eigen::VectorXd q, qd;
  Wrench reaction, sensed;
  Eigen::Vector3d ee_acc;
  Eigen::VectorXd actuator_force, ctrl;
  double cost = 0;
};

class Recorder : public RunObserver {
 public:
  void OnSample(const Sample& s) override {
    Row r;
    r.t = s.t;
    r.q = s.q;
    r.qd = s.qd;
    r.reaction = s.reaction;
    r.sensed = s.sensed ? s.sensed_reaction : s.reaction;
    r.ee_acc = s.ee_acc;
    const mjModel* m = model;
    r.actuator_force = Eigen::Map<const Eigen::VectorXd>(s.data->actuator_force, m->nu);
    r.ctrl = Eigen::Map<const Eigen::VectorXd>(s.data->ctrl, m->nu);
    r.cost = s.cost;
    rows.push_back(r);
  }
  const mjModel* model = nullptr;
  std::vector<Row> rows;
};

struct Outcome {
  RunResult result;
  std::vector<Row> rows;
  std::unique_ptr<PreparedRun> run;
};

Outcome RunIt(const std::string& example, const std::vector<std::string>& sets) {
  Outcome out;
  out.run = PrepareRun(LoadScenario(example, sets));
  out.run->setup.check_planner_isolation = true;
  Recorder rec;
  rec.model = out.run->model.get();
  out.result = basereact::Run(out.run->setup, *out.run->planner, {&rec});
  out.rows = std::move(rec.rows);
  return out;
}

bool SameWrench(const Wrench& a, const Wrench& b) {
  return a.force == b.force && a.moment == b.moment;
}

class RealismTest : public MujocoTest {};

// A realism path with no imperfection: a no-load speed so high that the arm motors (which have
// no torque bound to scale) never meet it. The run then goes through everything realism adds (a
// nominal model, sensed state and reaction, the controller on the nominal model's own mjData) and
// must reproduce the ideal run: bit for bit on a mounted base; on a floating base to round-off (the
// controller's inverse dynamics on a second mjData rounds the last bit differently now and then;
// measured: 1 ulp of ctrl), 1e-9 of each signal's peak. Two planners re-plan on a floating base
// by iterating from the measured state (local, horizon): their optimizers turn that last bit into
// differences within their tolerances, so for them the integral of G agrees to 1e-6 (horizon)
// and 1e-4 (local, whose runs are chaotic: docs/planners.md; measured 2.7e-5).
struct IdentityCase {
  std::string example, strategy, base;
};

class RealismIdentityTest : public MujocoTest,
                            public ::testing::WithParamInterface<IdentityCase> {};

double Peak(const std::vector<Row>& rows, double (*of)(const Row&)) {
  double peak = 0;
  for (const Row& r : rows) peak = std::max(peak, of(r));
  return peak;
}

TEST_P(RealismIdentityTest, RealismWithoutImperfectionsIsTheIdealRun) {
  const IdentityCase& c = GetParam();
  const std::vector<std::string> sets = {"planner=" + c.strategy, "base=" + c.base};
  std::vector<std::string> realism = sets;
  realism.push_back("realism.arm_motor.max_speed=1e300");
  Outcome ideal = RunIt(c.example, sets);
  Outcome real = RunIt(c.example, realism);
  ASSERT_TRUE(ideal.result.ok) << ideal.result.reason;
  ASSERT_TRUE(real.result.ok) << real.result.reason;
  ASSERT_EQ(ideal.run->setup.realism, nullptr);
  ASSERT_NE(real.run->setup.realism, nullptr);
  ASSERT_NE(real.run->nominal_model(), real.run->model.get());
  ASSERT_EQ(ideal.rows.size(), real.rows.size());
  double g_ideal = 0, g_real = 0;
  for (size_t i = 0; i < ideal.rows.size(); ++i) {
    g_ideal += ideal.rows[i].cost;
    g_real += real.rows[i].cost;
  }
  EXPECT_NEAR(g_real, g_ideal, (c.strategy == "local" ? 1e-4 : 1e-6) * g_ideal);
  if (c.base == "floating" && (c.strategy == "local" || c.strategy == "horizon")) return;
  const double tol = c.base == "mounted" ? 0 : 1e-9;
  const double q_tol =
      tol * Peak(ideal.rows, [](const Row& r) { return r.q.cwiseAbs().maxCoeff(); });
  const double f_tol =
      tol * Peak(ideal.rows, [](const Row& r) { return r.reaction.force.cwiseAbs().maxCoeff(); });
  const double u_tol =
      tol * Peak(ideal.rows, [](const Row& r) { return r.ctrl.cwiseAbs().maxCoeff(); });
  for (size_t i = 0; i < ideal.rows.size(); ++i) {
    const Row &a = ideal.rows[i], &b = real.rows[i];
    ASSERT_LE((a.q - b.q).cwiseAbs().maxCoeff(), q_tol) << "q at t = " << a.t;
    ASSERT_LE((a.reaction.force - b.reaction.force).cwiseAbs().maxCoeff(), f_tol)
        << "force at t = " << a.t;
    ASSERT_LE((a.ctrl - b.ctrl).cwiseAbs().maxCoeff(), u_tol) << "ctrl at t = " << a.t;
    ASSERT_TRUE(SameWrench(b.sensed, b.reaction)) << "sensed differs at t = " << a.t;
  }
}

std::vector<IdentityCase> IdentityCases() {
  std::vector<IdentityCase> cases;
  for (const char* base : {"mounted", "floating"}) {
    for (const char* strategy : {"unoptimized", "pseudoinverse", "local", "rns", "horizon",
                                 "global", "base-actuators", "balancing-arm"}) {
      cases.push_back({"example1", strategy, base});
    }
    for (const char* example : {"example2", "example3", "example4", "example5", "example6"}) {
      cases.push_back({example, "unoptimized", base});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Strategies, RealismIdentityTest, ::testing::ValuesIn(IdentityCases()),
                         [](const auto& info) {
                           std::string name = info.param.example + "_" + info.param.strategy + "_" +
                                              info.param.base;
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

// Every strategy on both bases runs under the flight preset (a knowledge error of a floating
// base's centre of mass once broke the compensated floating models' index).
TEST_F(RealismTest, EveryStrategyRunsUnderFlight) {
  for (const char* base : {"mounted", "floating"}) {
    for (const char* strategy : {"unoptimized", "pseudoinverse", "local", "rns", "horizon",
                                 "global", "base-actuators", "balancing-arm"}) {
      Outcome o = RunIt("example1", {std::string("planner=") + strategy,
                                     std::string("base=") + base, "realism.preset=\"flight\""});
      EXPECT_TRUE(o.result.ok) << strategy << " " << base << ": " << o.result.reason;
    }
  }
}

// physics_substeps = 0 (the flight preset's): the fewest physics steps per tick that make the
// step no longer than the shortest lag of the model's motors; 1 under continuous control.
TEST_F(RealismTest, AutoSubstepsMakeTheStepNoLongerThanTheShortestLag) {
  auto substeps = [](const char* example, const char* strategy, const char* dt,
                     const std::vector<std::string>& more) {
    std::vector<std::string> sets = {std::string("planner=") + strategy,
                                     "realism.preset=\"flight\"", std::string("sim.dt=") + dt};
    sets.insert(sets.end(), more.begin(), more.end());
    return PrepareRun(LoadScenario(example, sets))->scenario.realism.physics_substeps;
  };
  EXPECT_EQ(substeps("example1", "unoptimized", "0.001", {}), 1);     // 1 ms against 1.4 ms
  EXPECT_EQ(substeps("example1", "unoptimized", "0.01", {}), 8);      // the arm's 1.4 ms
  EXPECT_EQ(substeps("example1", "base-actuators", "0.01", {}), 10);  // the proof masses' 1 ms
  EXPECT_EQ(substeps("example1", "unoptimized", "0.01", {"realism.physics_substeps=3"}), 3);
  EXPECT_EQ(substeps("example1", "unoptimized", "0.01", {"realism.arm_motor.time_constant_s=0"}),
            1);
}

// The joint classes: the flight preset's arm motors and encoders come from the class named by
// arm_joints (the encoders' errors divided by its gear ratio); ideal has none whatever the class.
TEST(ArmJointsTest, TheClassSetsTheFlightMotorsAndEncoders) {
  const RealismSettings hd = RealismPreset("flight", "harmonic-drive");
  EXPECT_EQ(hd.arm_motor.limit, 82);
  EXPECT_EQ(hd.encoder.resolution_rad, 4.79e-7);
  const RealismSettings ssrms = RealismPreset("flight", "ssrms");
  EXPECT_EQ(ssrms.arm_motor.limit, 2332);
  EXPECT_NEAR(ssrms.arm_motor.friction / ssrms.arm_motor.limit, 4.7 / 82, 1e-15);
  EXPECT_NEAR(ssrms.encoder.resolution_rad, 4.79e-7 * 100 / 7500, 1e-20);
  EXPECT_NEAR(ssrms.encoder.rate_noise_rad_s, 4.2e-3 * 100 / 7500, 1e-18);
  EXPECT_EQ(ssrms.wheel.limit, hd.wheel.limit);  // the devices are not the arm's joints
  const RealismSettings ideal = RealismPreset("ideal", "ssrms");
  EXPECT_TRUE(ideal.IsIdeal());
  EXPECT_THROW(RealismPreset("flight", "no-such-joint"), InputError);
}

TEST_F(RealismTest, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  auto run = [](int seed) {
    return RunIt("example1", {"realism.preset=\"flight\"", "realism.seed=" + std::to_string(seed)});
  };
  Outcome a = run(1), b = run(1), c = run(2);
  ASSERT_TRUE(a.result.ok && b.result.ok && c.result.ok) << a.result.reason;
  ASSERT_EQ(a.rows.size(), b.rows.size());
  bool differs = false;
  for (size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_TRUE(a.rows[i].q == b.rows[i].q && SameWrench(a.rows[i].sensed, b.rows[i].sensed))
        << "seed 1 twice differs at t = " << a.rows[i].t;
    differs = differs || !SameWrench(a.rows[i].sensed, c.rows[i].sensed);
  }
  EXPECT_TRUE(differs);
}

// White noise alone: sensed - true has the set sigma. 3 axes x 2001 ticks (example 6, 2 s) per
// channel kind; the sample std of N normal draws has a relative std of 1/sqrt(2N) (0.9% here):
// 5% is > 5 sigma.
TEST_F(RealismTest, ForceTorqueNoiseHasTheSetSigma) {
  Outcome o = RunIt("example6", {"realism.ft.noise_n=0.05", "realism.ft.noise_nm=0.02"});
  ASSERT_TRUE(o.result.ok) << o.result.reason;
  double sf = 0, sm = 0, mean_f = 0;
  long n = 0;
  for (const Row& r : o.rows) {
    Eigen::Vector3d df = r.sensed.force - r.reaction.force;
    Eigen::Vector3d dm = r.sensed.moment - r.reaction.moment;
    sf += df.squaredNorm();
    sm += dm.squaredNorm();
    mean_f += df.sum();
    n += 3;
  }
  ASSERT_GT(n, 3000);
  EXPECT_NEAR(std::sqrt(sf / n), 0.05, 0.05 * 0.05);
  EXPECT_NEAR(std::sqrt(sm / n), 0.02, 0.02 * 0.05);
  EXPECT_NEAR(mean_f / n, 0, 5 * 0.05 / std::sqrt(static_cast<double>(n)));
}

TEST_F(RealismTest, ADelayOfKTicksShiftsTheSensedReactionByExactlyKTicks) {
  const int k = 3;
  Outcome o = RunIt("example2", {"realism.ft.delay_ticks=" + std::to_string(k)});
  ASSERT_TRUE(o.result.ok) << o.result.reason;
  for (size_t i = 0; i < o.rows.size(); ++i) {
    const Wrench& expected = o.rows[i >= k ? i - k : 0].reaction;
    ASSERT_TRUE(SameWrench(o.rows[i].sensed, expected)) << "at t = " << o.rows[i].t;
  }
}

// friction_solver = basereact, the flight preset's: the joints' friction at every RK4 stage and
// in the tick's forward pass is StageFriction's (realism/friction.h). A whole flight run follows
// MuJoCo's constraint solver (friction_solver = mujoco) to rounding: every joint angle within
// 1e-9 rad and the integral of G within 1e-9 relative (measured: ~1e-14). The two solvers round
// differently, so a run that went through StageFriction is not bit-identical. The joint law is
// computed torque here: the friction-compensated servo differentiates the quantized encoder angles,
// so a rounding difference that moves one reading across a quantization step (4.8e-7 rad) changes
// its rate estimate by a step's worth and the runs part by ~1e-6 rad (measured): a property of the
// servo, not of the solver under test.
TEST_F(RealismTest, StageFrictionFollowsMujocosSolveToRounding) {
  for (const char* base : {"mounted", "floating"}) {
    // replanning from the sensed state: the two solves' rounding reaches the plan (from the
    // reference, example 1's two runs are bit-identical, which would leave `differs` nothing
    // to check)
    const std::vector<std::string> flight = {
        "realism.preset=\"flight\"", "realism.joint_control=\"computed-torque\"",
        "realism.replan_from=\"sensed\"", std::string("base=") + base};
    std::vector<std::string> reference = flight;
    reference.push_back("realism.friction_solver=\"mujoco\"");
    Outcome a = RunIt("example1", flight), b = RunIt("example1", reference);
    ASSERT_TRUE(a.result.ok && b.result.ok) << a.result.reason << " " << b.result.reason;
    ASSERT_EQ(a.rows.size(), b.rows.size());
    double ga = 0, gb = 0, dq = 0;
    bool differs = false;
    for (size_t i = 0; i < a.rows.size(); ++i) {
      ga += a.rows[i].cost;
      gb += b.rows[i].cost;
      dq = std::max(dq, (a.rows[i].q - b.rows[i].q).cwiseAbs().maxCoeff());
      differs = differs || a.rows[i].q != b.rows[i].q;
    }
    EXPECT_TRUE(differs) << base;
    EXPECT_LE(dq, 1e-9) << base;
    EXPECT_NEAR(ga / gb, 1, 1e-9) << base;
  }
}

// Without friction in the truth model the solver has nothing to solve: the run is MuJoCo's, bit
// for bit (encoder noise keeps it a realism run).
TEST_F(RealismTest, TheFrictionSolverWithoutFrictionChangesNothing) {
  const std::vector<std::string> sets = {"realism.encoder.noise_rad=1e-6",
                                         "realism.arm_motor.damping=0.5"};
  std::vector<std::string> reference = sets;
  reference.push_back("realism.friction_solver=\"mujoco\"");
  Outcome a = RunIt("example1", sets), b = RunIt("example1", reference);
  ASSERT_TRUE(a.result.ok && b.result.ok) << a.result.reason;
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_TRUE(a.rows[i].q == b.rows[i].q && SameWrench(a.rows[i].reaction, b.rows[i].reaction))
        << "at t = " << a.rows[i].t;
  }
}

TEST_F(RealismTest, ATorqueLimitClipsTheArmMotors) {
  const double limit = 4;
  Outcome free = RunIt("example1", {});
  Outcome limited = RunIt("example1", {"realism.arm_motor.limit=" + std::to_string(limit)});
  ASSERT_TRUE(free.result.ok && limited.result.ok) << limited.result.reason;
  double peak_free = 0, peak_limited = 0;
  for (const Row& r : free.rows)
    peak_free = std::max(peak_free, r.actuator_force.cwiseAbs().maxCoeff());
  for (const Row& r : limited.rows) {
    peak_limited = std::max(peak_limited, r.actuator_force.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(peak_free, 2 * limit);
  EXPECT_LE(peak_limited, limit);
  EXPECT_GT(limited.result.saturated_ticks, 0);
  EXPECT_NE(limited.result.first_saturation.find("at its force limit"), std::string::npos)
      << limited.result.first_saturation;
}

// On/off valves in a whole run: every thrust the truth gets is 0 or the full thrust, and each
// channel's impulse over the run is a whole number of bits (each bit a whole number of ticks).
TEST_F(RealismTest, ThrustersFireWholeMinimumImpulseBits) {
  Outcome o =
      RunIt("example1", {"planner=base-actuators", "base=floating",
                         "planners.base-actuators.devices=thrusters", "realism.preset=\"flight\""});
  ASSERT_TRUE(o.result.ok) << o.result.reason;
  const RealismSettings& r = o.run->scenario.realism;
  const double full = r.thruster.full_thrust, dt = o.run->scenario.dt;
  const long bit_ticks = std::lround(r.thruster.min_impulse_ns / (full * dt));
  ASSERT_GE(bit_ticks, 1);
  const long period = std::lround(1 / (r.thruster.valve_hz * dt));
  long fired = 0;
  for (int a : o.run->arm.thrusters) {
    // every whole valve period (from tick 0) is on for a whole number of bits
    for (size_t start = 0; start + period <= o.rows.size(); start += period) {
      long on_ticks = 0;
      for (size_t k = start; k < start + period; ++k) {
        const double u = o.rows[k].ctrl(a);
        ASSERT_TRUE(u == 0 || std::abs(u) == full) << u << " at t = " << o.rows[k].t;
        on_ticks += u != 0;
      }
      EXPECT_EQ(on_ticks % bit_ticks, 0) << "actuator " << a << " at tick " << start;
      fired += on_ticks;
    }
  }
  EXPECT_GT(fired, 0);
}

// Knowledge errors change the nominal model only; the planner, the controller and the compensator
// get the nominal model (and the planner's own arm model for a compensated strategy), never the
// truth.
TEST_F(RealismTest, KnowledgeErrorsChangeTheNominalModelOnly) {
  const std::vector<std::string> errors = {"realism.knowledge.mass_sigma=0.05",
                                           "realism.knowledge.com_sigma=0.05",
                                           "realism.knowledge.inertia_sigma=0.05"};
  for (const char* strategy : {"unoptimized", "base-actuators"}) {
    std::vector<std::string> sets = errors;
    sets.push_back(std::string("planner=") + strategy);
    auto run = PrepareRun(LoadScenario("example1", sets));
    ModelPtr file = LoadModel(run->scenario.model);
    const mjModel* truth = run->model.get();
    const mjModel* nominal = run->nominal_model();
    ASSERT_NE(nominal, truth);
    for (int b = 0; b < file->nbody; ++b) {
      EXPECT_EQ(truth->body_mass[b], file->body_mass[b]) << b;
      EXPECT_EQ(truth->body_ipos[3 * b], file->body_ipos[3 * b]) << b;
    }
    const int link = run->arm.link1_body;
    EXPECT_NE(nominal->body_mass[link], file->body_mass[link]);
    EXPECT_EQ(run->setup.nominal, nominal);
    EXPECT_NE(run->setup.planner.model, truth);
    if (run->scenario.compensated) {
      EXPECT_EQ(run->setup.planner.model, run->plan_model.get());
      ModelPtr plan_file = LoadModel(run->scenario.plan_model);
      // the same link, the same draw, in the planner's model of the arm
      EXPECT_EQ(run->plan_model->body_mass[run->plan_arm.link1_body], nominal->body_mass[link]);
      EXPECT_NE(run->plan_model->body_mass[run->plan_arm.link1_body],
                plan_file->body_mass[run->plan_arm.link1_body]);
    } else {
      EXPECT_EQ(run->setup.planner.model, nominal);
    }
  }
}

// The compensator is reset with the nominal model.
class SpyCompensator : public Compensator {
 public:
  explicit SpyCompensator(Compensator* inner) : inner_(inner) {}
  void Reset(const CompensatorSetup& s) override {
    model = s.model;
    inner_->Reset(s);
  }
  Eigen::VectorXd InitialAux() const override { return inner_->InitialAux(); }
  void Command(const double* qpos, const double* qvel, const Eigen::VectorXd& qdd,
               CompensatorCommand* out) override {
    inner_->Command(qpos, qvel, qdd, out);
  }
  void Observe(double t, const Wrench& w, bool saturated) override {
    inner_->Observe(t, w, saturated);
  }
  const mjModel* model = nullptr;

 private:
  Compensator* inner_;
};

TEST_F(RealismTest, TheCompensatorComputesWithTheNominalModel) {
  auto run = PrepareRun(
      LoadScenario("example1", {"planner=base-actuators", "realism.knowledge.mass_bias=0.1"}));
  SpyCompensator spy(run->setup.compensator);
  run->setup.compensator = &spy;
  RunResult r = basereact::Run(run->setup, *run->planner, {});
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(spy.model, run->nominal_model());
  EXPECT_NE(spy.model, run->model.get());
}

// payload.arm_masses: the payload's mass in multiples of the arm's links (the link1 subtree of
// the MJCF as written), on the tip body of the truth; the devices of a compensated model and a
// balancing arm are not the arm. mass_kg and arm_masses together are bad input.
TEST_F(RealismTest, APayloadInArmMassesIsThatManyArmMasses) {
  for (const char* strategy : {"unoptimized", "base-actuators", "balancing-arm"}) {
    auto run = PrepareRun(LoadScenario(
        "example1", {std::string("planner=") + strategy, "realism.payload.arm_masses=5"}));
    ModelPtr file = LoadModel(run->scenario.model);
    const ArmIndex file_arm = IndexArm(file.get());
    double links = 0;  // link1, link2, ... of the arm (the model's names)
    for (int b = 0; b < file->nbody; ++b) {
      const std::string name = mj_id2name(file.get(), mjOBJ_BODY, b);
      if (name.rfind("link", 0) == 0) links += file->body_mass[b];
    }
    ASSERT_GT(links, 0);
    EXPECT_DOUBLE_EQ(ArmMass(file.get(), file_arm), links) << strategy;
    EXPECT_DOUBLE_EQ(run->scenario.realism.payload.mass_kg, 5 * links) << strategy;
    const int tip = run->model->site_bodyid[run->arm.ee_site];
    EXPECT_NEAR(run->model->body_mass[tip], file->body_mass[tip] + 5 * links, 1e-12) << strategy;
  }
  EXPECT_THROW(
      LoadScenario("example1", {"realism.payload.arm_masses=1", "realism.payload.mass_kg=2"}),
      InputError);
}

// A payload grasped at the tip, known to the controller, on the mounted base: the arm follows the
// same joint trajectory, so the base feels in addition what accelerating the payload takes,
// -m_p a_p (momentum balance; a point mass at the tip site, whose acceleration is ee_acc; the
// reaction is the force the robot exerts on the station).
TEST_F(RealismTest, APayloadAddsWhatMomentumBalancePredicts) {
  const double mp = 2.0;
  Outcome bare = RunIt("example1", {});
  Outcome loaded = RunIt("example1", {"realism.payload.mass_kg=" + std::to_string(mp)});
  ASSERT_TRUE(bare.result.ok && loaded.result.ok) << loaded.result.reason;
  ASSERT_EQ(bare.rows.size(), loaded.rows.size());
  double err_plus = 0, err_minus = 0, scale = 0;  // |df -+ m_p a|^2, |m_p a|^2 summed
  for (size_t i = 0; i < bare.rows.size(); ++i) {
    Eigen::Vector3d df = loaded.rows[i].reaction.force - bare.rows[i].reaction.force;
    Eigen::Vector3d ma = mp * loaded.rows[i].ee_acc;
    err_plus += (df - ma).squaredNorm();
    err_minus += (df + ma).squaredNorm();
    scale += ma.squaredNorm();
  }
  ASSERT_GT(scale, 0);
  const double rel = std::sqrt(std::min(err_plus, err_minus) / scale);
  EXPECT_LT(rel, 0.02) << "rms error relative to rms m_p a";
  EXPECT_LT(err_minus, err_plus);  // the station is pushed opposite to the payload's acceleration
}

}  // namespace
}  // namespace basereact

// The flight joint servo's parts (sim/joint_servo.h, sim/nav_filter.h, sim/joint_metrics.h) and
// the replanning blend (model/joint_plan.h), each against what it must do in closed form, and a
// whole flight run that must report what the servo used.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/arm.h"
#include "model/joint_plan.h"
#include "realism/actuation.h"
#include "realism/random.h"
#include "sim/hardware.h"
#include "sim/joint_metrics.h"
#include "sim/joint_servo.h"
#include "sim/nav_filter.h"
#include "sim/runner.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

constexpr double kDt = 0.001;

// One joint's plan of constant acceleration a from (q0, v0), `n` knots from t0.
JointPlan Parabola(double t0, int n, double q0, double v0, double a) {
  JointPlan p;
  p.Reset(t0, kDt, 1);
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    p.Append(Eigen::VectorXd::Constant(1, q0 + v0 * t + 0.5 * a * t * t),
             Eigen::VectorXd::Constant(1, v0 + a * t), Eigen::VectorXd::Constant(1, a));
  }
  return p;
}

TEST(JointPlanBlendTest, StartsOnThePreviousPlanAndEndsOnTheNewOne) {
  const JointPlan previous = Parabola(0, 40, 0.1, 0.5, 2.0);
  JointPlan plan = Parabola(0.04, 60, 0.13, 0.4, -1.0);
  const JointPlan made = plan;
  plan.BlendFrom(previous, 0.02);
  Eigen::VectorXd q, qd, qdd, p, pd, pdd;
  plan.Evaluate(0.04, &q, &qd, &qdd);
  previous.Evaluate(0.04, &p, &pd, &pdd);  // extrapolated at its last knot's acceleration
  EXPECT_NEAR(q(0), p(0), 1e-15);
  EXPECT_NEAR(qd(0), pd(0), 1e-15);
  EXPECT_NEAR(qdd(0), pdd(0), 1e-15);
  for (double t : {0.06, 0.07, 0.099}) {
    plan.Evaluate(t, &q, &qd, &qdd);
    made.Evaluate(t, &p, &pd, &pdd);
    EXPECT_EQ(q(0), p(0)) << t;
    EXPECT_EQ(qdd(0), pdd(0)) << t;
  }
  // in between, the position is between the two plans' (w in [0, 1])
  plan.Evaluate(0.05, &q, &qd, &qdd);
  previous.Evaluate(0.05, &p, &pd, &pdd);
  Eigen::VectorXd n, nd, ndd;
  made.Evaluate(0.05, &n, &nd, &ndd);
  EXPECT_NEAR(q(0), 0.5 * (p(0) + n(0)), 1e-12);  // w(1/2) = 1/2
}

TEST(ReversalCounterTest, CountsCrossingsOfTheWholeBandOnly) {
  ReversalCounter c(1, 0.1);
  for (double v : {0.0, 0.05, -0.05, 0.2, 0.05, -0.05, 0.15, -0.2, -0.3, 0.0, 0.3}) {
    c.Add(Eigen::VectorXd::Constant(1, v));
  }
  EXPECT_EQ(c.counts()[0], 2);  // +0.2 -> -0.2 -> +0.3; the excursions inside the band count none
}

TEST(TorqueStepMeterTest, TheLargestStepAndTheLargestAtAReplanning) {
  TorqueStepMeter m;
  m.Add(Eigen::Vector2d(0, 0), 0.000, true);  // the first tick has no step
  m.Add(Eigen::Vector2d(1, -3), 0.001, false);
  m.Add(Eigen::Vector2d(1.5, -3), 0.002, true);
  EXPECT_DOUBLE_EQ(m.max_step(), 3);
  EXPECT_DOUBLE_EQ(m.max_step_t(), 0.001);
  EXPECT_DOUBLE_EQ(m.max_replan_step(), 0.5);
}

// A unit-inertia joint driven by the servo's commanded acceleration plus a constant disturbance,
// exact positions: the observer's estimate converges to the disturbance, the rate estimate to the
// rate.
TEST(JointServoTest, TheObserverFindsAConstantDisturbance) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  const ArmIndex arm = IndexArm(m.get());
  std::vector<NominalJoint> joints(arm.n());  // no friction, no lag
  ServoSettings settings;
  TrackingGains gains;
  const ServoBandwidths b = DeriveServoBandwidths(gains, settings, 0, kDt);
  EXPECT_DOUBLE_EQ(b.natural, 40);
  EXPECT_DOUBLE_EQ(b.rate, 200);
  EXPECT_DOUBLE_EQ(b.observer, 80);  // min(2 w_n, 1 / (4 * 1.5 ms)) = min(80, 167)
  JointServo servo(m.get(), arm, joints, settings, b, kDt);
  Eigen::VectorXd qpos = Eigen::VectorXd::Zero(m->nq), qvel = Eigen::VectorXd::Zero(m->nv);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.n()), v = Eigen::VectorXd::Zero(arm.n());
  const double disturbance = -3.0, command = 1.0;  // rad/s^2
  Eigen::VectorXd ctrl = Eigen::VectorXd::Zero(m->nu);
  Eigen::VectorXd estimate;
  for (int k = 0; k < 500; ++k) {
    for (int i = 0; i < arm.n(); ++i) {
      qpos(arm.qpos[i]) = q(i);
      qvel(arm.dofs[i]) = v(i);
    }
    servo.Estimate(arm, qpos.data(), qvel.data());
    estimate = Eigen::VectorXd::Zero(arm.n());
    for (int i = 0; i < arm.n(); ++i) estimate(i) = qvel(arm.dofs[i]);
    // the law's acceleration less the correction, held over the tick, plus the disturbance
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(arm.n(), command) - servo.correction();
    servo.AddFeedForward(Eigen::VectorXd::Zero(arm.n()), u, ctrl.data());
    const Eigen::VectorXd a = u + Eigen::VectorXd::Constant(arm.n(), disturbance);
    q += kDt * v + 0.5 * kDt * kDt * a;
    v += kDt * a;
  }
  for (int i = 0; i < arm.n(); ++i) {
    EXPECT_NEAR(servo.correction()(i), disturbance, 0.01 * std::abs(disturbance)) << i;
    // compensated: the joint accelerates at the command; the estimate trails it by its lag
    EXPECT_NEAR(estimate(i), v(i), 0.02 * std::abs(v(i))) << i;
  }
  EXPECT_EQ(ctrl, Eigen::VectorXd::Zero(m->nu));  // no friction: no feed-forward
}

TEST(JointServoTest, TheFeedForwardIsTheNominalFrictionAlongTheReferenceRate) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  const ArmIndex arm = IndexArm(m.get());
  std::vector<NominalJoint> joints(arm.n(), NominalJoint{4.0, 2.0, 0.0014, 82});
  ServoSettings settings;
  JointServo servo(m.get(), arm, joints, settings,
                   DeriveServoBandwidths(TrackingGains{}, settings, 0.0014, kDt), kDt);
  Eigen::VectorXd ctrl = Eigen::VectorXd::Zero(m->nu);
  Eigen::VectorXd qd_ref(arm.n());
  qd_ref << 0.5, -0.5, 0.0;
  servo.AddFeedForward(qd_ref, Eigen::VectorXd::Zero(arm.n()), ctrl.data());
  const double c0 = m->dof_damping[arm.dofs[0]];
  // the Coulomb part under-compensated by feedforward_fraction (0.8), the viscous part whole
  EXPECT_NEAR(ctrl(arm.actuators[0]), 0.8 * 4.0 * std::tanh(50.0) + (2.0 - c0) * 0.5, 1e-12);
  EXPECT_NEAR(ctrl(arm.actuators[1]), -ctrl(arm.actuators[0]), 1e-12);
  EXPECT_EQ(ctrl(arm.actuators[2]), 0);
}

TEST(NominalArmJointsTest, SeededDrawsAroundTheDataSheet) {
  ModelPtr m = LoadModel(SourcePath("models/planar4_mounted.xml"));
  const ArmIndex arm = IndexArm(m.get());
  RealismSettings r = RealismPreset("flight");
  r.knowledge.friction_sigma = 0;
  for (const NominalJoint& j : NominalArmJoints(m.get(), arm, r)) {
    EXPECT_EQ(j.friction, r.arm_motor.friction);
    EXPECT_EQ(j.damping, r.arm_motor.damping);
    EXPECT_EQ(j.time_constant_s, r.arm_motor.time_constant_s);
    EXPECT_EQ(j.limit, r.arm_motor.limit);
  }
  r.knowledge.friction_sigma = 0.2;
  double sum = 0, sq = 0;
  int n = 0;
  for (int seed = 0; seed < 200; ++seed) {
    r.seed = seed;
    const std::vector<NominalJoint> a = NominalArmJoints(m.get(), arm, r);
    EXPECT_EQ(a[0].friction, NominalArmJoints(m.get(), arm, r)[0].friction);  // seeded
    for (const NominalJoint& j : a) {
      const double e = j.friction / r.arm_motor.friction - 1;
      sum += e;
      sq += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0, 0.02);
  EXPECT_NEAR(std::sqrt(sq / n), 0.2, 0.02);
}

// A base drifting at constant velocity and spin, measured with the flight navigation noise: the
// filter's pose error is about sqrt(sigma_pose sigma_rate dt), far below the measurement's.
TEST(NavigationFilterTest, FusesThePoseWithTheRates) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_floating.xml"));
  const ArmIndex arm = IndexArm(m.get());
  ASSERT_TRUE(arm.floating);
  NavigationSettings nav;
  nav.position_noise_m = 0.005;
  nav.attitude_noise_rad = 8.2e-5;
  nav.velocity_noise_m_s = 1e-3;
  nav.rate_noise_rad_s = 1e-4;
  NavigationFilter filter(arm, nav, kDt, 7);
  Rng rng(7, "test");
  const Eigen::Vector3d v(0.01, -0.02, 0.005), w(0, 0, 0.01);
  Eigen::VectorXd qpos = Eigen::VectorXd::Zero(m->nq), qvel = Eigen::VectorXd::Zero(m->nv);
  double sq_p = 0, sq_raw = 0, sq_a = 0;
  int n = 0;
  const int ticks = 30000;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    const Eigen::Vector3d p = v * t;
    const double angle = w(2) * t;
    for (int i = 0; i < 3; ++i) {
      qpos(arm.free_qpos + i) = p(i) + nav.position_noise_m * rng.Normal();
      qvel(arm.free_dof + i) = v(i) + nav.velocity_noise_m_s * rng.Normal();
      qvel(arm.free_dof + 3 + i) = w(i) + nav.rate_noise_rad_s * rng.Normal();
    }
    const double noisy = angle + nav.attitude_noise_rad * rng.Normal();
    qpos(arm.free_qpos + 3) = std::cos(noisy / 2);
    qpos(arm.free_qpos + 4) = qpos(arm.free_qpos + 5) = 0;
    qpos(arm.free_qpos + 6) = std::sin(noisy / 2);
    const double raw = qpos(arm.free_qpos) - p(0);
    Eigen::VectorXd truth = qpos;
    for (int i = 0; i < 3; ++i) truth(arm.free_qpos + i) = p(i);
    filter.Update(truth.data(), qvel, &qpos);
    if (k < ticks / 2) continue;  // settled from the start's draw (time constant 5 s)
    sq_p += std::pow(qpos(arm.free_qpos) - p(0), 2);
    sq_raw += raw * raw;
    sq_a += std::pow(2 * std::atan2(qpos(arm.free_qpos + 6), qpos(arm.free_qpos + 3)) - angle, 2);
    ++n;
  }
  const double expected_p = std::sqrt(0.005 * 1e-3 * kDt);   // 7.1e-5 m
  const double expected_a = std::sqrt(8.2e-5 * 1e-4 * kDt);  // 2.9e-6 rad
  EXPECT_NEAR(std::sqrt(sq_raw / n), 0.005, 0.0002);
  EXPECT_LT(std::sqrt(sq_p / n), 2 * expected_p);
  EXPECT_GT(std::sqrt(sq_p / n), 0.3 * expected_p);
  EXPECT_LT(std::sqrt(sq_a / n), 2 * expected_a);
}

// A flight run reports its joint law, the servo's bandwidths and the nominal joints it drew; the
// old law is still there when asked for.
TEST(JointServoTest, AFlightRunReportsItsJointLaw) {
  for (const char* law : {"friction-compensated", "computed-torque"}) {
    std::unique_ptr<PreparedRun> run = PrepareRun(LoadScenario(
        "example1",
        {"realism.preset=\"flight\"", std::string("realism.joint_control=\"") + law + "\""}));
    const RunResult r = basereact::Run(run->setup, *run->planner, {});
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.joint_control, law);
    EXPECT_EQ(r.reversals.size(), 3u);
    EXPECT_GT(r.max_torque_step, 0);
    if (std::string(law) == "friction-compensated") {
      EXPECT_EQ(r.servo_rate_cutoff, 200);
      EXPECT_EQ(r.nominal_friction.size(), 3u);
    } else {
      EXPECT_TRUE(r.nominal_friction.empty());
    }
  }
}

// The tracking gains are the scenario's where the loop's delay allows them (the paper arms at
// 1 ms) and capped at 1 / (4 (tau_m + 1.5 dt)) with their damping ratio kept where it does not
// (a station-class joint at its 10 ms tick).
TEST(JointServoTest, TheTrackingGainsRespectTheLoopsDelay) {
  TrackingGains gains;  // kp 900, kd 60: w_n 30 rad/s, zeta 1
  const TrackingGains paper = ServoTrackingGains(gains, 0.0014, 0.001);
  EXPECT_EQ(paper.kp, gains.kp);
  EXPECT_EQ(paper.kd, gains.kd);
  const TrackingGains station = ServoTrackingGains(gains, 0.005, 0.01);
  const double bound = 1 / (4 * (0.005 + 0.015));  // 12.5 rad/s
  EXPECT_NEAR(std::sqrt(station.kp), bound, 1e-12);
  EXPECT_NEAR(station.kd / (2 * std::sqrt(station.kp)), gains.kd / (2 * std::sqrt(gains.kp)),
              1e-12);
  const ServoBandwidths b = DeriveServoBandwidths(station, ServoSettings{}, 0.005, 0.01);
  EXPECT_NEAR(b.natural, bound, 1e-12);
  EXPECT_NEAR(b.observer, bound, 1e-12);  // min(2 w_n, the bound)
}

TEST(JointServoTest, TheServoNeedsDigitalControl) {
  EXPECT_THROW(PrepareRun(LoadScenario(
                   "example1", {"realism.preset=\"flight\"", "realism.control=\"continuous\""})),
               InputError);
}

// On the station base the arm's sensors do not see the station or its rack: the sensed state has
// the support joints at rest where they were at the first tick, however they move (the encoders'
// and the navigation's noise is for the arm's joints only).
TEST(HardwareTest, TheStationAndItsRackAreNotSensed) {
  std::unique_ptr<PreparedRun> run = PrepareRun(LoadScenario(
      "example1", {"base=station", "station.rack=\"hard\"", "realism.preset=\"flight\""}));
  const mjModel* m = run->model.get();
  const ArmIndex& arm = run->arm;
  ASSERT_FALSE(arm.support_joints.empty());
  Hardware hardware(m, arm, run->nominal_model(), run->nominal_arm, *run->setup.realism, 0.001,
                    TrackingGains{});
  DataPtr d = MakeData(m);
  mj_forward(m, d.get());
  hardware.SenseState(d.get());
  const Eigen::VectorXd first = hardware.sensed_qpos();
  for (int i = 0; i < m->nq; ++i) d->qpos[i] += 1e-3;  // everything moves
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.1;
  hardware.SenseState(d.get());
  for (int j : arm.support_joints) {
    const int n = m->jnt_type[j] == mjJNT_FREE ? 7 : 1;
    for (int k = 0; k < n; ++k) {
      const int a = m->jnt_qposadr[j] + k;
      EXPECT_EQ(hardware.sensed_qpos()(a), first(a)) << j;
    }
  }
  for (int v : arm.support_dofs) EXPECT_EQ(hardware.sensed_qvel()(v), 0) << v;
  for (int i = 0; i < arm.n(); ++i) {  // the arm's joints are sensed
    EXPECT_NEAR(hardware.sensed_qpos()(arm.qpos[i]), d->qpos[arm.qpos[i]], 1e-5);
  }
}

}  // namespace
}  // namespace basereact

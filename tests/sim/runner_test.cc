// Whole runs: every registered planner on every paper example and base, and what a run must
// conserve and measure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "model/compensator.h"
#include "model/reaction.h"
#include "model/rollout.h"
#include "planners/planners.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "sim/runner.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

// Records what the tests check at every sample.
class Recorder : public RunObserver {
 public:
  explicit Recorder(const PreparedRun* run) : run_(run), scratch_(MakeData(run->model.get())) {}

  void OnSample(const Sample& s) override {
    const mjModel* m = run_->model.get();
    const mjData* d = s.data;
    // independent reaction from the logged motion (q, qd, qdd of every DOF)
    Wrench w = ReactionFromMomentum(m, scratch_.get(), run_->arm, d->qpos, d->qvel, d->qacc);
    double scale = s.reaction.force.norm() + s.reaction.moment.norm();
    peak_scale = std::max(peak_scale, scale);
    max_reaction_mismatch = std::max({max_reaction_mismatch, (w.force - s.reaction.force).norm(),
                                      (w.moment - s.reaction.moment).norm()});
    // total momentum of the robot (base and arm) about the world origin
    mju_copy(scratch_->qpos, d->qpos, m->nq);
    mju_copy(scratch_->qvel, d->qvel, m->nv);
    mj_kinematics(m, scratch_.get());
    mj_comPos(m, scratch_.get());
    mj_comVel(m, scratch_.get());
    mj_subtreeVel(m, scratch_.get());
    double mass = m->body_subtreemass[0];
    Eigen::Vector3d com = Eigen::Map<const Eigen::Vector3d>(scratch_->subtree_com);
    Eigen::Vector3d P = mass * Eigen::Map<const Eigen::Vector3d>(scratch_->subtree_linvel);
    Eigen::Vector3d L = Eigen::Map<const Eigen::Vector3d>(scratch_->subtree_angmom) + com.cross(P);
    max_momentum = std::max({max_momentum, P.norm(), L.norm()});
    // arm momentum scale: link1 subtree
    int b = run_->arm.link1_body;
    arm_momentum =
        std::max(arm_momentum,
                 m->body_subtreemass[b] *
                     Eigen::Map<const Eigen::Vector3d>(scratch_->subtree_linvel + 3 * b).norm());
    if (s.step_end > 0) ++step_ends;
    last_t = s.t;
  }

  const PreparedRun* run_;
  DataPtr scratch_;
  double peak_scale = 0, max_reaction_mismatch = 0, max_momentum = 0, arm_momentum = 0;
  int step_ends = 0;
  double last_t = 0;
};

using Case = std::tuple<std::string, std::string, std::string>;  // example, planner, base

// Planners whose defaults are the paper-faithful reproduction: they must stay faithful, so where
// they misbehave (arm still moving at the end, path lost) that is reported, not asserted away.
const std::set<std::string> kFaithfulDefaults = {"local"};

class PlannerRunTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

// Every registered planner on every example and base: the run succeeds, never touches the
// simulated mjData, its measured reactions agree with momentum balance and, on a floating base,
// momentum is conserved; it follows the path closed-loop (< 1 mm, orientation < 1 mrad) and
// ends with the arm nearly at rest, unless its defaults are the paper-faithful ones.
TEST_P(PlannerRunTest, TracksPathAndMeasuresReaction) {
  auto [example, planner, base] = GetParam();
  Scenario s = LoadScenario(example, {"planner=" + planner, "base=" + base});
  auto run = PrepareRun(s);
  run->setup.check_planner_isolation = true;
  SummaryStats stats;
  Recorder recorder(run.get());
  RunResult result = basereact::Run(run->setup, *run->planner, {&stats, &recorder});
  RecordProperty("cost_integral", std::to_string(stats.cost_integral()));
  RecordProperty("max_path_err", std::to_string(stats.max_path_err()));
  RecordProperty("final_joint_speed", std::to_string(stats.final_joint_speed()));
  ASSERT_TRUE(result.ok) << result.reason;

  EXPECT_GT(stats.peak_force(), 1.0);  // the maneuver does push on the base
  EXPECT_EQ(recorder.step_ends, s.plan_steps);
  EXPECT_NEAR(recorder.last_t, run->path->duration(), s.dt);
  EXPECT_LT(recorder.max_reaction_mismatch, 1e-6 * recorder.peak_scale);
  RecordProperty("momentum_drift", std::to_string(recorder.max_momentum / recorder.arm_momentum));
  if (base == "floating") {
    // no external force: the total momentum stays at its initial zero, up to RK4's error, which
    // grows where a plan jumps the acceleration (the smooth baselines: < 1e-8, tested below)
    EXPECT_GT(recorder.arm_momentum, 0.1);
    if (!kFaithfulDefaults.count(planner)) {
      EXPECT_LT(recorder.max_momentum, 1e-6 * recorder.arm_momentum);
    }
  }
  if (kFaithfulDefaults.count(planner)) {
    std::cout << example << " " << planner << " " << base << " (paper-faithful): max path err "
              << stats.max_path_err() << " m, final |qd| " << stats.final_joint_speed()
              << " rad/s, momentum drift " << recorder.max_momentum / recorder.arm_momentum
              << " of the arm's\n";
    return;
  }
  EXPECT_LT(stats.max_path_err(), 1e-3);
  EXPECT_LT(stats.max_ori_err(), 1e-3);
  EXPECT_LT(stats.final_joint_speed(), 0.05);
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (int k = 1; k <= 6; ++k) {
    for (const PlannerEntry& planner : PlannerList()) {
      if (planner.compensated()) continue;  // compensated_test.cc
      for (const char* base : {"mounted", "floating"}) {
        cases.emplace_back("example" + std::to_string(k), planner.name, base);
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Examples, PlannerRunTest, ::testing::ValuesIn(AllCases()),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" +
                                  std::get<2>(info.param);
                         });

// With a smooth plan (the baselines) RK4 at 1 ms conserves the floating robot's momentum to
// 1e-8 of the arm's (Euler drifts by 1e-2).
TEST(MomentumTest, SmoothPlansConserveMomentumTightly) {
  for (const char* example : {"example1", "example3", "example5", "example6"}) {
    for (const char* planner : {"unoptimized", "pseudoinverse"}) {
      auto run =
          PrepareRun(LoadScenario(example, {"base=floating", std::string("planner=") + planner}));
      Recorder recorder(run.get());
      ASSERT_TRUE(basereact::Run(run->setup, *run->planner, {&recorder}).ok);
      EXPECT_GT(recorder.arm_momentum, 0.1);
      EXPECT_LT(recorder.max_momentum, 1e-8 * recorder.arm_momentum) << example << " " << planner;
    }
  }
}

// Example 1: holding joint 1 or 3 leaves the path out of reach, so the automatic choice of the
// unoptimized planner holds joint 2; setting joint 1 fails as bad input.
TEST(UnoptimizedTest, Example1HoldsJoint2) {
  auto run = PrepareRun(LoadScenario("example1", {"planner=unoptimized"}));
  run->planner->Reset(run->setup.planner);
  auto info = run->planner->Info();
  ASSERT_FALSE(info.empty());
  EXPECT_EQ(info[0].second, "[2]");

  auto held1 = PrepareRun(
      LoadScenario("example1", {"planner=unoptimized", "planners.unoptimized.held=[1]"}));
  SummaryStats stats;
  RunResult result = basereact::Run(held1->setup, *held1->planner, {&stats});
  EXPECT_TRUE(!result.ok || stats.max_path_err() > 1e-3)
      << "holding joint 1 should leave the path out of reach";
}

// A planner written outside planners/ plugs into the run loop through the Planner interface
// (docs/planners.md, "Adding a planner"): damped least squares, planning 10 ticks at a time.
class DampedLeastSquaresPlanner : public Planner {
 public:
  void Reset(const PlannerSetup& setup) override {
    setup_ = setup;
    rollout_ = std::make_unique<KinematicRollout>(setup_);
  }
  void Plan(const PlannerState& state, JointPlan* plan) override {
    plan->Reset(state.time, setup_.sim_dt, setup_.arm->n());
    Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
    auto law = [](const RolloutPoint& p) {
      // damped least squares, self-motion damped
      const Eigen::MatrixXd& A = p.task.A;
      Eigen::MatrixXd AAt = A * A.transpose();
      AAt.diagonal().array() += 1e-9;
      Eigen::MatrixXd Ad = A.transpose() * AAt.inverse();
      Eigen::MatrixXd N = Eigen::MatrixXd::Identity(A.cols(), A.cols()) - Ad * A;
      return Eigen::VectorXd(Ad * (p.xdd_cmd - p.task.h) - 5.0 * N * p.qd_a);
    };
    rollout_->Run(state.time, 10, law, &qpos, &qvel, plan);  // 10 ticks ahead
    ++plans;
  }
  int plans = 0;

 private:
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
};

TEST(CustomPlannerTest, PlugsIntoRunLoop) {
  auto run = PrepareRun(LoadScenario("example3"));
  DampedLeastSquaresPlanner planner;
  SummaryStats stats;
  RunResult result = basereact::Run(run->setup, planner, {&stats});
  ASSERT_TRUE(result.ok) << result.reason;
  EXPECT_LT(stats.max_path_err(), 1e-3);
  EXPECT_EQ(planner.plans, result.plan_calls);
  EXPECT_GE(planner.plans, static_cast<int>(run->path->duration() / (10 * 0.001)));
}

// A planner whose law blows up fails the run with a reason instead of crashing or going on.
class DivergingPlanner : public Planner {
 public:
  void Reset(const PlannerSetup& setup) override {
    n_ = setup.arm->n();
    dt_ = setup.sim_dt;
  }
  void Plan(const PlannerState& state, JointPlan* plan) override {
    plan->Reset(state.time, dt_, n_);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n_), a = Eigen::VectorXd::Constant(n_, 1e300);
    plan->Append(q, a, a * 1e300);  // infinite acceleration reference
  }

 private:
  int n_ = 0;
  double dt_ = 0;
};

TEST(RunFailureTest, NonFiniteStateFailsLoudly) {
  auto run = PrepareRun(LoadScenario("example1"));
  DivergingPlanner planner;
  SummaryStats stats;
  RunResult result = basereact::Run(run->setup, planner, {&stats});
  EXPECT_FALSE(result.ok);
  EXPECT_FALSE(result.reason.empty());
  EXPECT_LT(stats.result().sim_steps, 5);
}

// A diverged state's matrices are non-finite; Eigen's SVD of them is undefined (it read out of
// bounds in rns's law: global's warm start crashed on ssrms_5000kg without the planners' time
// scaling). The SVD users answer NaN instead.
TEST(RunFailureTest, NonFiniteMatricesGiveNanNotACrash) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 7);
  A(1, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(MinSingularValue(A)));
  A(1, 4) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(MinSingularValue(A)));
  EXPECT_DOUBLE_EQ(MinSingularValue(Eigen::MatrixXd::Identity(3, 7)), 1);
}

}  // namespace
}  // namespace basereact

namespace basereact {
namespace {

// The isolation check can fail: a planner that reaches the simulated mjData through a side
// channel (here an observer that leaks it) and writes to it is caught.
const mjData* g_leaked = nullptr;

class LeakingObserver : public RunObserver {
 public:
  void OnSample(const Sample& s) override { g_leaked = s.data; }
};

class TamperingPlanner : public PseudoinversePlanner {
 public:
  TamperingPlanner() : PseudoinversePlanner(PseudoinverseSettings{}) {}
  void Plan(const PlannerState& state, JointPlan* plan) override {
    if (g_leaked) const_cast<mjData*>(g_leaked)->qvel[0] += 1e-3;
    PseudoinversePlanner::Plan(state, plan);
  }
};

// A compensator that counts its Resets and otherwise is the one it wraps.
class CountingCompensator : public Compensator {
 public:
  explicit CountingCompensator(std::unique_ptr<Compensator> inner) : inner_(std::move(inner)) {}
  void Reset(const CompensatorSetup& setup) override {
    ++resets;
    inner_->Reset(setup);
  }
  Eigen::VectorXd InitialAux() const override { return inner_->InitialAux(); }
  void Command(const double* qpos, const double* qvel, const Eigen::VectorXd& qdd_arm,
               CompensatorCommand* out) override {
    inner_->Command(qpos, qvel, qdd_arm, out);
  }
  void Observe(double t, const Wrench& measured, bool saturated) override {
    inner_->Observe(t, measured, saturated);
  }
  std::vector<std::string> DiagnosticNames() const override { return inner_->DiagnosticNames(); }
  void Diagnostics(std::vector<double>* values) const override { inner_->Diagnostics(values); }
  std::vector<std::pair<std::string, std::string>> Info() const override { return inner_->Info(); }
  int resets = 0;

 private:
  std::unique_ptr<Compensator> inner_;
};

// The auxiliary joints at the first sample.
class FirstAux : public RunObserver {
 public:
  void OnSample(const Sample& s) override {
    if (!seen) aux_q = s.aux_q;
    seen = true;
  }
  bool seen = false;
  Eigen::VectorXd aux_q;
};

// Run assembly builds a compensated strategy once and leaves its compensator to Run, which
// resets it exactly once and starts the auxiliary joints (the counter-arm) at its InitialAux.
TEST(RunCompensatorTest, ResetOnceByRunAuxiliaryJointsStartAtInitialAux) {
  auto run = PrepareRun(LoadScenario("example1", {"planner=balancing-arm"}));
  ASSERT_NE(run->compensator, nullptr);
  ASSERT_EQ(run->setup.compensator, run->compensator.get());
  CountingCompensator counting(std::move(run->compensator));
  run->setup.compensator = &counting;
  FirstAux first;
  RunResult r = basereact::Run(run->setup, *run->planner, {&first});
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(counting.resets, 1);
  const Eigen::VectorXd home = counting.InitialAux();
  ASSERT_TRUE(first.seen);
  ASSERT_GT(home.size(), 0);
  ASSERT_GT(home.norm(), 0) << "a home pose at the model's qpos0 would not test the placement";
  ASSERT_EQ(first.aux_q.size(), home.size());
  EXPECT_EQ(first.aux_q, home);
}

TEST(PlannerIsolationTest, WritingTheSimulatedDataFailsTheRun) {
  auto run = PrepareRun(LoadScenario("example1"));
  run->setup.check_planner_isolation = true;
  TamperingPlanner planner;
  LeakingObserver leak;
  RunResult result = basereact::Run(run->setup, planner, {&leak});
  g_leaked = nullptr;
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("changed the simulated mjData"), std::string::npos) << result.reason;
}

}  // namespace
}  // namespace basereact

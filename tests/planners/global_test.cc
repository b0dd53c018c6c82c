// Planner `global` (paper Sec. IV.A): on every example and base its measured integral of G is no
// larger than every local planner's; the search converges (small gradient), predicts what the
// simulation measures, keeps the path (mode "path") or reaches the end pose at rest
// ("free_path"), reports its iterations, and takes its settings strictly. Also the B-spline
// basis and the open-loop prediction of a planner it builds on.
#include "planners/global/global.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "model/bspline.h"
#include "planners/planners.h"
#include "sim/runner.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

struct Outcome {
  RunResult result;
  double cost_integral = 0, max_path_err = 0, final_path_err = 0, final_joint_speed = 0;
  GlobalPlanner::Result search;  // for planner `global`
  std::vector<PlannerIteration> iterations;
};

// Runs a scenario with overrides (e.g. "planner=global", "base=floating").
Outcome RunExample(const std::string& example, const std::vector<std::string>& overrides) {
  auto run = PrepareRun(LoadScenario(example, overrides));
  Outcome out;
  run->setup.planner.on_iteration = [&](const PlannerIteration& it) {
    out.iterations.push_back(it);
  };
  SummaryStats stats;
  out.result = basereact::Run(run->setup, *run->planner, {&stats});
  out.cost_integral = stats.cost_integral();
  out.max_path_err = stats.max_path_err();
  out.final_path_err = stats.ToJson()["final_path_err"];
  out.final_joint_speed = stats.final_joint_speed();
  if (auto* global = dynamic_cast<GlobalPlanner*>(run->planner.get()))
    out.search = global->result();
  return out;
}

// ---- against every local planner, every example and base -------------------------------------

using Case = std::tuple<int, std::string>;  // example, base

class GlobalAgainstLocalTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

// The requirement: a measured integral of G no larger than local's, rns's and
// horizon's; the path kept within 1 mm; at rest at the end; a converged search.
TEST_P(GlobalAgainstLocalTest, NoLargerIntegralThanLocalPlanners) {
  const auto& [k, base] = GetParam();
  const std::string example = "example" + std::to_string(k);
  Outcome global = RunExample(example, {"planner=global", "base=" + base});
  ASSERT_TRUE(global.result.ok) << global.result.reason;
  for (const char* local : {"local", "rns", "horizon"}) {
    Outcome other = RunExample(example, {std::string("planner=") + local, "base=" + base});
    // a local planner whose run fails has no integral to beat
    if (!other.result.ok) continue;
    EXPECT_LE(global.cost_integral, other.cost_integral)
        << local << " " << other.cost_integral << " vs global " << global.cost_integral;
  }
  EXPECT_LE(global.max_path_err, 1e-3);
  // the search ended on a convergence test, not on its budget, at the optimum: no higher than
  // L-BFGS converged tightly (ftol_rel 1e-9, the default until LM) from the same start. LM
  // stops on a step's decrease (ftol_rel 1e-6): measured at most 1e-5 above it (example 5
  // mounted), 4.6 % below it on example 3 (L-BFGS stops at a worse point there); its gradient
  // is then 1e-5 to 7e-3 of the start's, left along directions where J is flat
  EXPECT_TRUE(global.search.status == 3 || global.search.status == 4) << global.search.status;
  Outcome tight = RunExample(
      example, {"planner=global", "base=" + base, "planners.global.algorithm=\"LD_LBFGS\"",
                "planners.global.ftol_rel=1e-9"});
  ASSERT_TRUE(tight.result.ok) << tight.result.reason;
  EXPECT_LT(tight.search.gradient_norm, 1e-3 * tight.search.start_gradient_norm)
      << tight.search.gradient_norm << " vs " << tight.search.start_gradient_norm;
  EXPECT_LE(global.search.cost, tight.search.cost * (1 + 3e-5))
      << global.search.cost << " vs L-BFGS " << tight.search.cost;
  // the prediction the search minimized is what the sensors measure, to 5%
  EXPECT_NEAR(global.search.cost, global.cost_integral, 0.05 * global.cost_integral);
}

INSTANTIATE_TEST_SUITE_P(Examples, GlobalAgainstLocalTest,
                         ::testing::Combine(::testing::Range(1, 7),
                                            ::testing::Values("mounted", "floating")),
                         [](const auto& info) {
                           return "example" + std::to_string(std::get<0>(info.param)) + "_" +
                                  std::get<1>(info.param);
                         });

// ---- the small case in detail ------------------------------------------------------------------

class GlobalTest : public MujocoTest {};

TEST_F(GlobalTest, SmallCaseBeatsLocalAndConverges) {
  Outcome global = RunExample("example1", {"planner=global"});
  Outcome local = RunExample("example1", {"planner=local"});
  ASSERT_TRUE(global.result.ok) << global.result.reason;
  ASSERT_TRUE(local.result.ok) << local.result.reason;
  EXPECT_LE(global.cost_integral, local.cost_integral);
  EXPECT_GT(global.search.variables, 0);
  EXPECT_GT(global.search.iterations, 2);
  // the gradient at the solution, in absolute terms (N^2 s per rad/s of a coefficient): LM
  // leaves 0.15 of the start's 24 (J within 6e-6 of its optimum, the test above); L-BFGS at
  // ftol_rel 1e-9 under 1e-3
  EXPECT_LT(global.search.gradient_norm, 0.2) << global.search.gradient_norm;
  Outcome tight =
      RunExample("example1", {"planner=global", "planners.global.algorithm=\"LD_LBFGS\"",
                              "planners.global.ftol_rel=1e-9"});
  EXPECT_LT(tight.search.gradient_norm, 1e-3) << tight.search.gradient_norm;
  EXPECT_LT(global.search.cost, 0.9 * global.search.start_cost);  // the search did the work
  EXPECT_LE(global.max_path_err, 1e-3);
}

// The gradient NLopt is given (residual Jacobian, scaled variables) is the derivative of the
// objective: against central differences of the objective itself, at the solution's stage.
TEST_F(GlobalTest, GradientMatchesTheObjective) {
  auto run = PrepareRun(LoadScenario("example3", {"planner=global"}));
  auto* global = dynamic_cast<GlobalPlanner*>(run->planner.get());
  PlanFromStart(*global, run->setup.planner);
  const int n = global->result().variables;
  ASSERT_GT(n, 0);
  // a point near the solution (y = 0 is the stage's start, the warm start)
  std::vector<double> y(n), grad(n), unused;
  for (int i = 0; i < n; ++i) y[i] = 0.3 * std::sin(1.0 + i);
  const double f = global->Objective(y.data(), grad.data());
  ASSERT_LT(f, 1e6);
  double worst = 0, scale = 0;
  for (int i = 0; i < n; ++i) {
    const double h = 1e-3;
    std::vector<double> yp = y, ym = y;
    yp[i] += h;
    ym[i] -= h;
    double fd =
        (global->Objective(yp.data(), nullptr) - global->Objective(ym.data(), nullptr)) / (2 * h);
    worst = std::max(worst, std::abs(fd - grad[i]));
    scale = std::max(scale, std::abs(fd));
  }
  EXPECT_LT(worst, 1e-3 * scale) << "worst " << worst << " of " << scale;
}

TEST_F(GlobalTest, ReportsItsIterations) {
  Outcome global = RunExample("example2", {"planner=global"});
  ASSERT_TRUE(global.result.ok) << global.result.reason;
  const auto& it = global.iterations;
  ASSERT_GE(it.size(), 3u);
  // the start first, the solution last (one more gradient), evaluations counted up, the best
  // cost a non-increasing curve that ends at the solution
  EXPECT_EQ(it.front().iteration, 0);
  EXPECT_DOUBLE_EQ(it.front().cost, global.search.start_cost);
  EXPECT_DOUBLE_EQ(it.back().cost, global.search.cost);
  EXPECT_DOUBLE_EQ(it.back().best_cost, global.search.cost);
  EXPECT_DOUBLE_EQ(it.back().gradient_norm, global.search.gradient_norm);
  EXPECT_EQ(it.back().evals, global.search.evals);
  EXPECT_EQ(it.back().iteration, global.search.iterations + 1);
  for (size_t i = 1; i < it.size(); ++i) {
    EXPECT_GE(it[i].evals, it[i - 1].evals);
    EXPECT_LE(it[i].best_cost, it[i - 1].best_cost);
    EXPECT_GE(it[i].wall_s, it[i - 1].wall_s);
  }
  EXPECT_GT(it.back().evals, it.front().evals);
  EXPECT_LT(it.back().cost, it.front().cost);
}

// Mode (b): the end-effector path is free, the end poses are not. The path-specified optimum is a
// point of the free-path problem, so its integral is lower still.
TEST_F(GlobalTest, FreePathReachesTheEndPoseAtRest) {
  for (const std::string base : {"mounted", "floating"}) {
    // no hold: the last sample is the last tick of the maneuver, before any settling
    Outcome path = RunExample("example1", {"planner=global", "base=" + base});
    Outcome free = RunExample(
        "example1", {"planner=global", "base=" + base, "planners.global.mode=\"free_path\""});
    ASSERT_TRUE(free.result.ok) << free.result.reason;
    ASSERT_TRUE(path.result.ok) << path.result.reason;
    // the path really left the straight line, and came back to its end
    EXPECT_GT(free.max_path_err, 0.01) << base;
    EXPECT_LE(free.final_path_err, 1e-3) << base;
    EXPECT_LT(free.cost_integral, path.cost_integral) << base;
    // at rest after it: the joints stopped within a few ticks of T
    Outcome held = RunExample("example1", {"planner=global", "base=" + base, "sim.hold=0.05",
                                           "planners.global.mode=\"free_path\""});
    ASSERT_TRUE(held.result.ok) << held.result.reason;
    EXPECT_LE(held.final_joint_speed, 1e-3) << base;
    EXPECT_LE(held.final_path_err, 1e-4) << base;
  }
}

TEST_F(GlobalTest, WarmStartsFromRnsAndLocal) {
  Outcome rns = RunExample("example2", {"planner=global"});
  Outcome local = RunExample("example2", {"planner=global", "planners.global.warm_start=\"local\"",
                                          "planners.global.warm_settings.rest_weight=100"});
  Outcome rest = RunExample("example2", {"planner=global", "planners.global.warm_start=\"none\""});
  for (const Outcome* o : {&rns, &local, &rest}) {
    ASSERT_TRUE(o->result.ok) << o->result.reason;
    EXPECT_LT(o->search.cost, o->search.start_cost);
  }
  EXPECT_TRUE(std::isfinite(rns.search.warm_cost));
  EXPECT_TRUE(std::isfinite(local.search.warm_cost));
  EXPECT_TRUE(std::isnan(rest.search.warm_cost));
  EXPECT_EQ(rest.search.start, "rest");
  // the same optimum from different starts (one redundant joint: a convex-looking problem)
  EXPECT_NEAR(local.search.cost, rns.search.cost, 1e-3 * rns.search.cost);
  EXPECT_NEAR(rest.search.cost, rns.search.cost, 1e-3 * rns.search.cost);
}

// Every NLopt algorithm offered reaches the default's (LM's) optimum on the small case, at
// ftol_rel 1e-9 (at the default 1e-6 the derivative-free ones stop up to 0.4 % above it).
TEST_F(GlobalTest, AlgorithmsAgree) {
  Outcome lbfgs = RunExample("example1", {"planner=global"});
  ASSERT_TRUE(lbfgs.result.ok) << lbfgs.result.reason;
  for (const char* algorithm : {"LD_LBFGS", "LD_SLSQP", "LD_MMA", "LD_TNEWTON_PRECOND_RESTART",
                                "LN_BOBYQA", "LN_NEWUOA_BOUND", "LN_SBPLX"}) {
    Outcome other =
        RunExample("example1", {"planner=global", "planners.global.max_evals=20000",
                                "planners.global.ftol_rel=1e-9",
                                std::string("planners.global.algorithm=\"") + algorithm + "\""});
    ASSERT_TRUE(other.result.ok) << other.result.reason;
    EXPECT_NEAR(other.search.cost, lbfgs.search.cost, 2e-3 * lbfgs.search.cost) << algorithm;
  }
}

TEST_F(GlobalTest, SettingsAreStrict) {
  auto expect_input_error = [](const std::vector<std::string>& overrides, const std::string& what) {
    std::vector<std::string> o = {"planner=global"};
    o.insert(o.end(), overrides.begin(), overrides.end());
    try {
      PrepareRun(LoadScenario("example1", o));
      ADD_FAILURE() << "accepted: " << overrides.front();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_input_error({"planners.global.mode=\"both\""}, "mode");
  expect_input_error({"planners.global.intervals=1"}, "intervals");
  expect_input_error({"planners.global.mode=\"free_path\"", "planners.global.intervals=3"},
                     "intervals");
  expect_input_error({"planners.global.eval_ticks=10"}, "eval_ticks");
  expect_input_error({"planners.global.algorithm=\"LD_FOO\""}, "LD_FOO");
  expect_input_error({"planners.global.continuity=\"jerk\""}, "continuity");
  expect_input_error({"planners.global.fd_step=0"}, "fd_step");
  expect_input_error({"planners.global.accel_weight=-1"}, "accel_weight");
  expect_input_error({"planners.global.speed=1"}, "speed");
  expect_input_error({"planners.global.warm_start=\"global\""}, "warm_start");
  expect_input_error({"planners.global.warm_start=\"base-actuators\""}, "compensated");
  expect_input_error({"planners.global.warm_start=\"fast\""}, "unknown planner 'fast'");
  expect_input_error({"planners.global.warm_start=\"none\"", "planners.global.warm_settings.x=1"},
                     "warm_settings");
  expect_input_error({"planners.global.warm_settings.damping=-1"}, "damping");
  expect_input_error({"planners.global.free_orientation=2"}, "free_orientation");
  // the partitions are checked against the model at Reset, the warm start's too
  for (const std::vector<std::string>& o :
       {std::vector<std::string>{"planners.global.redundant=[7]"},
        std::vector<std::string>{"planners.global.warm_start=\"horizon\"",
                                 "planners.global.warm_settings.redundant=[7]"}}) {
    std::vector<std::string> overrides = {"planner=global"};
    overrides.insert(overrides.end(), o.begin(), o.end());
    auto run = PrepareRun(LoadScenario("example1", overrides));
    try {
      basereact::Run(run->setup, *run->planner, {});
      ADD_FAILURE() << "accepted redundant joint 7 of 3: " << o.back();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("redundant joint 7"), std::string::npos) << e.what();
    }
  }
}

// ---- building blocks
// -----------------------------------------------------------------------------

TEST(UniformBSplineTest, PartitionOfUnityDerivativesAndEnds) {
  const double T = 1.7;
  UniformBSpline s(T, 5, 3);
  ASSERT_EQ(s.size(), 8);
  for (double t : {0.0, 0.01, 0.3, 0.34, 0.9, 1.36, 1.69, T}) {
    EXPECT_NEAR(s.Basis(t).sum(), 1.0, 1e-12) << t;
    EXPECT_NEAR(s.Basis(t, 1).sum(), 0.0, 1e-9) << t;
    // derivatives against central differences
    if (t > 1e-3 && t < T - 1e-3) {
      const double h = 1e-6;
      Eigen::VectorXd fd = (s.Basis(t + h) - s.Basis(t - h)) / (2 * h);
      EXPECT_LT((fd - s.Basis(t, 1)).cwiseAbs().maxCoeff(), 1e-6) << t;
      Eigen::VectorXd fd2 = (s.Basis(t + h, 1) - s.Basis(t - h, 1)) / (2 * h);
      EXPECT_LT((fd2 - s.Basis(t, 2)).cwiseAbs().maxCoeff(), 1e-4) << t;
    }
    // local support: at most degree + 1 functions are non-zero
    EXPECT_LE((s.Basis(t).array().abs() > 0).count(), 4) << t;
  }
  // clamped: the end coefficients are the end values; the first two fix the start slope,
  // -p/h and p/h (h = T / S), and the last two the end slope, one-sided at 0 and T
  EXPECT_DOUBLE_EQ(s.Basis(0)(0), 1.0);
  EXPECT_DOUBLE_EQ(s.Basis(T)(7), 1.0);
  const double h = T / 5;
  Eigen::VectorXd slope = s.Basis(0, 1);
  EXPECT_NEAR(slope(0), -3 / h, 1e-9);
  EXPECT_NEAR(slope(1), 3 / h, 1e-9);
  EXPECT_NEAR(slope.tail(6).norm(), 0.0, 1e-12);
  Eigen::VectorXd end_slope = s.Basis(T, 1);
  EXPECT_NEAR(end_slope(6), -3 / h, 1e-9);
  EXPECT_NEAR(end_slope(7), 3 / h, 1e-9);
  EXPECT_THROW(s.Basis(0.5, 4), std::invalid_argument);
  // outside [0, T]: the end values, no motion
  EXPECT_DOUBLE_EQ(s.Basis(T + 1)(7), 1.0);
  EXPECT_DOUBLE_EQ(s.Basis(T + 1, 1).norm(), 0.0);
  EXPECT_DOUBLE_EQ(s.Basis(-1)(0), 1.0);
  EXPECT_THROW(UniformBSpline(0, 4, 3), std::invalid_argument);
  EXPECT_THROW(UniformBSpline(1, 0, 3), std::invalid_argument);
}

class PredictionTest : public MujocoTest {};

// The open-loop prediction of rns (the default warm start) is the motion the simulation makes.
TEST_F(PredictionTest, PredictedVelocitiesMatchTheSimulation) {
  for (const std::string base : {"mounted", "floating"}) {
    auto run = PrepareRun(LoadScenario("example2", {"planner=rns", "base=" + base}));
    KinematicRollout rollout(run->setup.planner);
    const double T = run->path->duration();
    auto planner = FindPlanner("rns").bind(FindPlanner("rns").settings().Defaults())->MakePlanner();
    planner->Reset(run->setup.planner);
    Eigen::MatrixXd predicted = PredictArmVelocities(*planner, run->setup.planner, &rollout, T);

    class Recorder : public RunObserver {
     public:
      void OnSample(const Sample& s) override { qd.push_back(s.qd); }
      std::vector<Eigen::VectorXd> qd;
    } recorder;
    RunResult r = basereact::Run(run->setup, *run->planner, {&recorder});
    ASSERT_TRUE(r.ok) << r.reason;
    ASSERT_EQ(predicted.cols(), TicksUntil(0, T, run->setup.planner.sim_dt) + 1);
    double worst = 0, peak = 0;
    for (int k = 0; k < predicted.cols() && k < static_cast<int>(recorder.qd.size()); ++k) {
      worst = std::max(worst, (predicted.col(k) - recorder.qd[k]).cwiseAbs().maxCoeff());
      peak = std::max(peak, recorder.qd[k].cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-3 * peak) << base << ": worst " << worst << " of " << peak << " rad/s";
  }
}

}  // namespace
}  // namespace basereact

// The optimization layer (src/optim): NLopt by name and its failure policy, both
// Levenberg-Marquardt implementations on problems with known answers, the forward-difference
// Jacobian, and the shared reaction objective against its numerical twin (central differences of
// its residuals and of J itself).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/redundancy.h"
#include "model/rollout.h"
#include "optim/finite_difference.h"
#include "optim/iteration_observer.h"
#include "optim/least_squares.h"
#include "optim/nlopt_solver.h"
#include "optim/reaction_objective.h"
#include "sim/runner.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

using optim::LeastSquaresOptions;
using optim::LeastSquaresResult;

// Rosenbrock's function, minimum 0 at (1, 1); gradient when asked.
double Rosenbrock(const double* x, double* grad) {
  const double a = 1 - x[0], b = x[1] - x[0] * x[0];
  if (grad) {
    grad[0] = -2 * a - 400 * x[0] * b;
    grad[1] = 200 * b;
  }
  return a * a + 100 * b * b;
}

TEST(NloptSolverTest, MinimizesRosenbrockWithAndWithoutGradient) {
  for (const char* name : {"LD_LBFGS", "LD_SLSQP", "LN_BOBYQA", "LN_SBPLX"}) {
    optim::NloptSolver solver(name, 2);
    solver.SetBounds(-5, 5);
    solver.SetXtolRel(1e-10);
    solver.SetFtolRel(1e-14);
    solver.SetMaxEvals(20000);
    solver.SetInitialStep(0.5);
    std::vector<double> x = {-1.2, 1.0};
    double fmin = 0;
    int status = solver.Minimize(Rosenbrock, &x, &fmin);
    EXPECT_GT(status, 0) << name;
    EXPECT_NEAR(x[0], 1, 1e-3) << name;
    EXPECT_NEAR(x[1], 1, 2e-3) << name;
    EXPECT_LT(fmin, 1e-6) << name;
  }
}

TEST(NloptSolverTest, HonoursBounds) {
  // the unconstrained minimum (1, 1) is outside: the bound x0 <= 0.5 is active
  optim::NloptSolver solver("LN_BOBYQA", 2);
  solver.SetBounds({-2, -2}, {0.5, 2});
  solver.SetXtolRel(1e-10);
  solver.SetMaxEvals(5000);
  std::vector<double> x = {-1, 1};
  double fmin = 0;
  solver.Minimize(Rosenbrock, &x, &fmin);
  EXPECT_LE(x[0], 0.5);
  EXPECT_NEAR(x[0], 0.5, 1e-4);
  EXPECT_NEAR(x[1], 0.25, 1e-3);
}

TEST(NloptSolverTest, EveryOutcomeIsAStatus) {
  // an objective that throws: a forced stop, no exception through NLopt
  optim::NloptSolver solver("LD_LBFGS", 2);
  solver.SetMaxEvals(100);
  std::vector<double> x = {0, 0};
  double fmin = 0;
  int calls = 0;
  int status = solver.Minimize(
      [&](const double*, double*) -> double {
        ++calls;
        throw std::runtime_error("boom");
      },
      &x, &fmin);
  EXPECT_EQ(status, optim::kNloptForcedStop);
  EXPECT_EQ(calls, 1);
  // a non-finite objective reaches NLopt as the failure penalty
  optim::NloptSolver bobyqa("LN_BOBYQA", 2);
  bobyqa.SetMaxEvals(30);
  x = {0, 0};
  status = bobyqa.Minimize(
      [](const double*, double*) { return std::numeric_limits<double>::quiet_NaN(); }, &x, &fmin);
  EXPECT_NE(status, 0);
  EXPECT_EQ(fmin, optim::kFailedEvaluation);
}

TEST(NloptSolverTest, OneTableOfNames) {
  EXPECT_TRUE(optim::IsNloptAlgorithm("LD_LBFGS"));
  EXPECT_TRUE(optim::IsNloptAlgorithm("LN_NEWUOA_BOUND"));
  EXPECT_FALSE(optim::IsNloptAlgorithm("LN_NEWUOA"));  // ignores bounds: not offered
  EXPECT_FALSE(optim::IsNloptAlgorithm("LM"));
  EXPECT_TRUE(optim::NeedsGradient("LD_MMA"));
  EXPECT_FALSE(optim::NeedsGradient("LN_COBYLA"));
  EXPECT_THROW(optim::NloptSolver("LN_FOO", 2), std::invalid_argument);
  EXPECT_NE(optim::NloptAlgorithmList().find("LD_TNEWTON_PRECOND_RESTART"), std::string::npos);
}

// A linear least-squares problem r = A x - b with its exact solution.
struct LinearProblem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, solution;
  LinearProblem() {
    A.resize(6, 3);
    A << 1, 2, 0, 0, 1, 1, 3, 0, 1, 1, 1, 1, -1, 2, 0, 0, 0, 4;
    b.resize(6);
    b << 1, -2, 3, 0.5, 2, -1;
    solution = A.colPivHouseholderQr().solve(b);
  }
  optim::ResidualFunction Residuals() const {
    return [this](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
      *r = A * x - b;
      return r->squaredNorm();
    };
  }
};

// Rosenbrock as residuals: r = [10 (x1 - x0^2), 1 - x0].
double RosenbrockResiduals(const Eigen::VectorXd& x, Eigen::VectorXd* r) {
  r->resize(2);
  (*r)(0) = 10 * (x(1) - x(0) * x(0));
  (*r)(1) = 1 - x(0);
  return r->squaredNorm();
}

using LeastSquaresFn = LeastSquaresResult (*)(const optim::ResidualFunction&, Eigen::VectorXd*,
                                              const LeastSquaresOptions&);

// Parameterized by name ("ours", "eigen"): ctest names a test by its parameter's value, and a
// function pointer's value is an address that changes from build to build.
class LeastSquaresTest : public ::testing::TestWithParam<std::string> {
 protected:
  LeastSquaresFn Solve() const {
    if (GetParam() == "eigen") return &optim::EigenLevenbergMarquardt;
    return static_cast<LeastSquaresFn>(&optim::LevenbergMarquardt);
  }
};

TEST_P(LeastSquaresTest, SolvesALinearProblem) {
  LinearProblem problem;
  LeastSquaresOptions options;
  options.max_evals = 200;
  options.ftol_rel = 1e-12;
  options.xtol_rel = 1e-12;
  options.fd.step = 1e-7;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  LeastSquaresResult result = Solve()(problem.Residuals(), &x, options);
  EXPECT_GT(result.status, 0);
  EXPECT_LE(result.evals, options.max_evals);
  EXPECT_LT((x - problem.solution).norm(), 1e-5) << x.transpose();
  EXPECT_NEAR(result.cost, (problem.A * problem.solution - problem.b).squaredNorm(), 1e-8);
}

TEST_P(LeastSquaresTest, SolvesRosenbrock) {
  LeastSquaresOptions options;
  options.max_evals = 2000;
  options.ftol_rel = 1e-14;
  options.xtol_rel = 1e-12;
  options.fd.step = 1e-8;
  Eigen::VectorXd x(2);
  x << -1.2, 1;
  LeastSquaresResult result = Solve()(RosenbrockResiduals, &x, options);
  EXPECT_GT(result.status, 0);
  EXPECT_NEAR(x(0), 1, 1e-4);
  EXPECT_NEAR(x(1), 1, 2e-4);
  EXPECT_LT(result.cost, 1e-8);
}

TEST_P(LeastSquaresTest, StaysInTheBudgetAndTheBounds) {
  LinearProblem problem;
  LeastSquaresOptions options;
  options.max_evals = 9;
  options.ftol_rel = 1e-15;
  options.xtol_rel = 1e-15;
  options.bound = 0.1;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  LeastSquaresResult result = Solve()(problem.Residuals(), &x, options);
  EXPECT_LE(result.evals, 9);
  EXPECT_LE(x.cwiseAbs().maxCoeff(), 0.1 + 1e-15);
  EXPECT_LT(result.cost, problem.b.squaredNorm());  // it moved downhill
}

TEST_P(LeastSquaresTest, AFailedStartIsAStatus) {
  LeastSquaresOptions options;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  LeastSquaresResult result = Solve()(
      [](const Eigen::VectorXd&, Eigen::VectorXd* r) {
        *r = Eigen::VectorXd::Zero(2);
        return optim::kFailedEvaluation;
      },
      &x, options);
  EXPECT_EQ(result.status, optim::kNloptFailure);
}

INSTANTIATE_TEST_SUITE_P(Ours, LeastSquaresTest, ::testing::Values("ours"));

// Ours with the caller's Jacobian: the forward-difference one given explicitly is the plain call
// bit for bit (iterates, evaluations counted); the exact one with per-variable bounds stops on
// the bound: Rosenbrock with x0 <= 0.5 has its constrained minimum at (0.5, 0.25).
TEST(LeastSquaresJacobianTest, CallersJacobianAndPerVariableBounds) {
  LeastSquaresOptions options;
  options.max_evals = 300;
  options.ftol_rel = 1e-14;
  options.xtol_rel = 1e-12;
  options.fd.step = 1e-7;
  const optim::ResidualFunction f = RosenbrockResiduals;
  Eigen::VectorXd a(2), b(2);
  a << -1.2, 1;
  b = a;
  const LeastSquaresResult plain = optim::LevenbergMarquardt(f, &a, options);
  const optim::JacobianFunction fd = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& r) {
    return optim::ForwardDifferenceJacobian(f, x, r, options.fd);
  };
  const LeastSquaresResult given = optim::LevenbergMarquardt(f, fd, &b, options);
  EXPECT_EQ(plain.evals, given.evals);
  EXPECT_EQ(plain.cost, given.cost);
  EXPECT_TRUE(a == b) << a.transpose() << " vs " << b.transpose();

  const optim::JacobianFunction exact = [](const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    Eigen::MatrixXd J(2, 2);
    J << -20 * x(0), 10, -1, 0;
    return J;
  };
  options.lower = Eigen::Vector2d(-2, -2);
  options.upper = Eigen::Vector2d(0.5, 2);
  Eigen::VectorXd x(2);
  x << -1.2, 1;
  const LeastSquaresResult bounded = optim::LevenbergMarquardt(f, exact, &x, options);
  EXPECT_LE(x(0), 0.5);
  EXPECT_NEAR(x(0), 0.5, 1e-6);
  // the steps are clipped onto the bounds, not solved with them: along the bound x1 approaches
  // 0.25 slowly and the step test stops it first (measured 0.2504)
  EXPECT_NEAR(x(1), 0.25, 1e-3);
  EXPECT_LE(bounded.evals, options.max_evals);
}
INSTANTIATE_TEST_SUITE_P(Eigen, LeastSquaresTest, ::testing::Values("eigen"));

// Broyden updates between forward-difference Jacobians. On a nearly affine problem (the planners'
// case: wrenches nearly affine in the variables): at tight tolerances the same minimum with fewer
// Jacobians; at a planner's tolerance (1e-3, horizon's) fewer evaluations of r and a cost within
// 1e-4 of the plain one's (the stopping test may fire on an updated Jacobian's step; measured
// 9 -> 6 evaluations, +1.9e-5). On Rosenbrock's curved valley, where updated Jacobians' steps
// fail, the re-evaluation after a failed step still reaches the minimum, even with unlimited
// updates.
TEST(LeastSquaresBroydenTest, FewerJacobiansSameMinimum) {
  LinearProblem linear;
  const optim::ResidualFunction nearly_affine = [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    *r = linear.A * x - linear.b;
    for (int i = 0; i < r->size(); ++i) (*r)(i) += 0.2 * std::sin(x(i % 3));
    return r->squaredNorm();
  };
  LeastSquaresOptions options;
  options.max_evals = 500;
  options.fd.step = 1e-7;
  struct Outcome {
    Eigen::VectorXd x;
    LeastSquaresResult result;
    int jacobians = 0;
  };
  auto solve = [&](const optim::ResidualFunction& f, Eigen::VectorXd x, int updates, double tol) {
    Outcome out;
    const optim::JacobianFunction fd = [&](const Eigen::VectorXd& xj, const Eigen::VectorXd& r) {
      ++out.jacobians;
      return optim::ForwardDifferenceJacobian(f, xj, r, options.fd);
    };
    LeastSquaresOptions o = options;
    o.ftol_rel = o.xtol_rel = tol;
    o.broyden_updates = updates;
    out.result = optim::LevenbergMarquardt(f, fd, &x, o);
    out.x = x;
    return out;
  };

  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
  const Outcome plain = solve(nearly_affine, zero, 0, 1e-14);
  const Outcome broyden = solve(nearly_affine, zero, 3, 1e-14);
  EXPECT_GT(plain.result.status, 0);
  EXPECT_GT(broyden.result.status, 0);
  EXPECT_LT((broyden.x - plain.x).norm(), 1e-6) << broyden.x.transpose();
  EXPECT_NEAR(broyden.result.cost, plain.result.cost, 1e-10);
  EXPECT_LT(broyden.jacobians, plain.jacobians);

  const Outcome plain_loose = solve(nearly_affine, zero, 0, 1e-3);
  const Outcome broyden_loose = solve(nearly_affine, zero, 3, 1e-3);
  EXPECT_LT(broyden_loose.result.evals, plain_loose.result.evals);
  EXPECT_LT(broyden_loose.result.cost, plain_loose.result.cost * (1 + 1e-4));

  Eigen::VectorXd start(2);
  start << -1.2, 1;
  for (int updates : {3, 1000}) {
    const Outcome rosenbrock = solve(RosenbrockResiduals, start, updates, 1e-14);
    EXPECT_GT(rosenbrock.result.status, 0) << updates;
    EXPECT_NEAR(rosenbrock.x(0), 1, 1e-4) << updates;
    EXPECT_NEAR(rosenbrock.x(1), 1, 2e-4) << updates;
    EXPECT_LE(rosenbrock.result.evals, options.max_evals);
  }
}

TEST(FiniteDifferenceTest, ForwardJacobianOfAKnownFunction) {
  // r = [x0^2 x1, sin(x1)]: J = [[2 x0 x1, x0^2], [0, cos(x1)]]
  optim::ResidualFunction f = [](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    r->resize(2);
    *r << x(0) * x(0) * x(1), std::sin(x(1));
    return r->squaredNorm();
  };
  Eigen::VectorXd x(2), r;
  x << 1.5, 0.3;
  f(x, &r);
  optim::FiniteDifference fd;
  fd.step = 1e-7;
  Eigen::MatrixXd J = optim::ForwardDifferenceJacobian(f, x, r, fd);
  Eigen::MatrixXd exact(2, 2);
  exact << 2 * 1.5 * 0.3, 1.5 * 1.5, 0, std::cos(0.3);
  EXPECT_LT((J - exact).cwiseAbs().maxCoeff(), 1e-6) << J;
  // backward at the upper bound, and only the first column
  fd.upper = 1.5;
  Eigen::MatrixXd J1 = optim::ForwardDifferenceJacobian(f, x, r, fd, 1);
  ASSERT_EQ(J1.cols(), 1);
  EXPECT_NEAR(J1(0, 0), exact(0, 0), 1e-6);
  // a failed neighbour: a zero column
  optim::ResidualFunction fails_in_x1 = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* rs) {
    f(xs, rs);
    return xs(1) != x(1) ? optim::kFailedEvaluation : rs->squaredNorm();
  };
  Eigen::MatrixXd J2 =
      optim::ForwardDifferenceJacobian(fails_in_x1, x, r, optim::FiniteDifference());
  EXPECT_TRUE(J2.col(1).isZero(0));
  EXPECT_GT(J2.col(0).norm(), 0);
}

TEST(IterationObserverTest, ReportsTheMonotoneBest) {
  std::vector<PlannerIteration> seen;
  optim::IterationObserver observer;
  observer.Report(0, 0, 1);  // no sink yet: nothing
  observer.Begin([&](const PlannerIteration& it) { seen.push_back(it); }, 0.25);
  observer.Report(0, 1, 5, 2);
  observer.set_stage(2);
  observer.Report(1, 3, 7);
  observer.Report(2, 5, 4);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0].plan_time, 0.25);
  EXPECT_EQ(seen[0].gradient_norm, 2);
  EXPECT_EQ(seen[1].best_cost, 5);
  EXPECT_EQ(seen[1].stage, 2);
  EXPECT_TRUE(std::isnan(seen[1].gradient_norm));
  EXPECT_EQ(seen[2].best_cost, 4);
  EXPECT_EQ(seen[2].evals, 5);
  EXPECT_GE(seen[2].wall_s, seen[0].wall_s);
}

// The shared objective on examples 1 (one redundant joint) and 5 (two), mounted and floating: a
// motion with constant redundant accelerations x over the first two planner steps.
class ReactionObjectiveTest : public MujocoTest,
                              public ::testing::WithParamInterface<std::tuple<int, std::string>> {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    auto [example, base] = GetParam();
    run_ = PrepareRun(
        LoadScenario("example" + std::to_string(example), {"planner=horizon", "base=" + base}));
    setup_ = run_->setup.planner;
    rollout_ = std::make_unique<KinematicRollout>(setup_);
    const RolloutPoint& p0 = rollout_->Evaluate(0, setup_.qpos0, setup_.qvel0);
    std::string choice;
    partition_ = StartPartition(setup_, p0.task.A, {}, "test", &choice);
    nr_ = static_cast<int>(partition_.redundant.size());
    objective_ = std::make_unique<optim::ReactionObjective>(setup_, rollout_.get(), nr_, 0.05);
    grid_.t0 = 0;
    grid_.t_end = 2 * setup_.StepLength();
    grid_.ticks = 12;
    grid_.dt = grid_.t_end / grid_.ticks;
  }

  double Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* r, double offset = 0) {
    auto law = [&](const RolloutPoint& p, int, optim::TickMotion* motion) {
      motion->qdd_r = x;
      motion->qdd_a =
          PartitionedAccelerations(partition_, p.task.A, p.task.h, p.xdd_cmd, motion->qdd_r);
      if (offset != 0) motion->offset = Eigen::VectorXd::Constant(p.xdd_cmd.size(), offset);
    };
    return objective_->Evaluate(grid_, setup_.qpos0, setup_.qvel0, law, r);
  }

  std::unique_ptr<PreparedRun> run_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  Partition partition_;
  int nr_ = 0;
  std::unique_ptr<optim::ReactionObjective> objective_;
  optim::RolloutGrid grid_;
};

TEST_P(ReactionObjectiveTest, CostIsTheSquaredNormOfTheResiduals) {
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nr_, 0.5, -0.8), r;
  double g = 0;
  auto law = [&](const RolloutPoint& p, int, optim::TickMotion* motion) {
    motion->qdd_r = x;
    motion->qdd_a = PartitionedAccelerations(partition_, p.task.A, p.task.h, p.xdd_cmd, x);
  };
  double f = objective_->Evaluate(grid_, setup_.qpos0, setup_.qvel0, law, &r, &g);
  ASSERT_FALSE(optim::Failed(f));
  EXPECT_EQ(r.size(), objective_->ResidualSize(grid_));
  EXPECT_NEAR(f, r.squaredNorm(), 1e-12 * f);
  // the effort term is the accel_weight part: J - int G = 0.05 |x|^2 T_grid
  EXPECT_NEAR(f - g, 0.05 * x.squaredNorm() * grid_.t_end, 1e-9 * f);
}

// The numerical twin: the forward-difference residual Jacobian the planners use against central
// differences, and 2 J_r^T r against central differences of J.
TEST_P(ReactionObjectiveTest, JacobianMatchesItsNumericalTwin) {
  optim::ResidualFunction f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    return Evaluate(x, r);
  };
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nr_, 0.4, -0.6), r;
  const double cost = f(x, &r);
  ASSERT_FALSE(optim::Failed(cost));
  optim::FiniteDifference fd;
  fd.step = 1e-6;
  Eigen::MatrixXd J = optim::ForwardDifferenceJacobian(f, x, r, fd);
  Eigen::MatrixXd central(r.size(), nr_);
  Eigen::VectorXd gradient(nr_);
  const double h = 1e-4;
  for (int i = 0; i < nr_; ++i) {
    Eigen::VectorXd xp = x, xm = x, rp, rm;
    xp(i) += h;
    xm(i) -= h;
    double fp = f(xp, &rp), fm = f(xm, &rm);
    central.col(i) = (rp - rm) / (2 * h);
    gradient(i) = (fp - fm) / (2 * h);
  }
  EXPECT_LT((J - central).norm(), 1e-4 * central.norm()) << (J - central).norm();
  Eigen::VectorXd g = 2 * J.transpose() * r;
  EXPECT_LT((g - gradient).norm(), 1e-4 * gradient.norm() + 1e-9)
      << g.transpose() << " vs " << gradient.transpose();
  EXPECT_GT(J.norm(), 0);  // the reaction depends on the redundant motion
}

TEST_P(ReactionObjectiveTest, LostPathIsTheFailurePenalty) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nr_), r;
  EXPECT_FALSE(optim::Failed(Evaluate(x, &r, 0.5 * optim::kLostPath)));
  EXPECT_EQ(Evaluate(x, &r, 1.5 * optim::kLostPath), optim::kFailedEvaluation);
  EXPECT_NEAR(r.squaredNorm(), optim::kFailedEvaluation, 1e-6 * optim::kFailedEvaluation);
  // non-finite accelerations fail too
  Eigen::VectorXd bad = Eigen::VectorXd::Constant(nr_, std::numeric_limits<double>::infinity());
  EXPECT_EQ(Evaluate(bad, &r), optim::kFailedEvaluation);
}

// The friction term (realism's nominal joint friction): exactly zero (bit for bit, residuals too)
// without friction or without weight; with both, J is still the squared norm of the residuals,
// n more per tick, the integral of G unchanged, and a motion that starts from rest (every moving
// joint's rate leaves zero) pays for it.
TEST_P(ReactionObjectiveTest, TheFrictionTermChargesEachCrossingAndIsZeroWithoutFriction) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nr_, 0.5, -0.8);
  Eigen::VectorXd r0;
  const double without = Evaluate(x, &r0);
  const int n = setup_.arm->n();
  PlannerSetup zero = setup_;
  zero.joint_friction = Eigen::VectorXd::Zero(n);
  optim::ReactionObjective zero_friction(zero, rollout_.get(), nr_, 0.05, 0.025);
  PlannerSetup with = setup_;
  with.joint_friction = Eigen::VectorXd::Constant(n, 4.7);
  with.stiction_speed = 0.01;
  optim::ReactionObjective zero_weight(with, rollout_.get(), nr_, 0.05, 0);
  optim::ReactionObjective friction(with, rollout_.get(), nr_, 0.05, 0.025);
  auto law = [&](const RolloutPoint& p, int, optim::TickMotion* motion) {
    motion->qdd_r = x;
    motion->qdd_a = PartitionedAccelerations(partition_, p.task.A, p.task.h, p.xdd_cmd, x);
  };
  Eigen::VectorXd r1, r2, r3;
  EXPECT_EQ(zero_friction.Evaluate(grid_, setup_.qpos0, setup_.qvel0, law, &r1), without);
  EXPECT_EQ(zero_weight.Evaluate(grid_, setup_.qpos0, setup_.qvel0, law, &r2), without);
  EXPECT_EQ(r1, r0);
  EXPECT_EQ(r2, r0);
  double g = 0;
  const double with_friction = friction.Evaluate(grid_, setup_.qpos0, setup_.qvel0, law, &r3, &g);
  ASSERT_FALSE(optim::Failed(with_friction));
  EXPECT_EQ(r3.size(), (6 + nr_ + n) * (grid_.ticks + 1));
  EXPECT_NEAR(with_friction, r3.squaredNorm(), 1e-12 * with_friction);
  double g0 = 0;
  objective_->Evaluate(grid_, setup_.qpos0, setup_.qvel0, law, &r0, &g0);
  EXPECT_EQ(g, g0);  // the integral of G is the reaction's alone
  EXPECT_GT(with_friction, without);
}

INSTANTIATE_TEST_SUITE_P(Examples, ReactionObjectiveTest,
                         ::testing::Combine(::testing::Values(1, 5),
                                            ::testing::Values("mounted", "floating")));

}  // namespace
}  // namespace basereact

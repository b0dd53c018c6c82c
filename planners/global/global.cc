#include "planners/global/global.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "optim/finite_difference.h"
#include "optim/least_squares.h"
#include "optim/nlopt_solver.h"
#include "planners/planners.h"
#include "planners/rns/rns.h"
#include "sys/errors.h"
#include "sys/interrupt.h"

namespace basereact {
namespace {

// |coefficient| bound (rad/s, m or rad): far outside any useful motion.
constexpr double kCoefficientBound = 1e3;

// Cubic splines: continuous accelerations of the redundant joints and of the path offsets.
constexpr int kDegree = 3;

const EnumNames<GlobalMode> kModeNames = {{GlobalMode::kPath, "path"},
                                          {GlobalMode::kFreePath, "free_path"}};
const EnumNames<GlobalContinuity> kContinuityNames = {
    {GlobalContinuity::kVelocity, "velocity"}, {GlobalContinuity::kAcceleration, "acceleration"}};

}  // namespace

// ---- settings -------------------------------------------------------------------------------

const SettingsDeclaration<GlobalSettings>& GlobalSettings::Declaration() {
  using S = GlobalSettings;
  const std::vector<std::string> algorithms = optim::LeastSquaresOrNloptNames();
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("global")
          .Enum("mode", &S::mode, kModeNames,
                "path: the path specified (the paper's (a)); free_path: only its end points, the "
                "path offsets searched too (b)")
          .Integer("intervals", &S::intervals, Closed(2, 64), "",
                   "S, B-spline intervals over the maneuver")
          .DependentRange(
              [](const S& s) { return Closed(s.mode == GlobalMode::kFreePath ? 4 : 2, 64); },
              "[2, 64]; [4, 64] with mode = \"free_path\"")
          .Enum("continuity", &S::continuity, kContinuityNames,
                "velocity: qd_r(0) measured, at rest at T; acceleration: also qdd_r = 0 at 0 and T")
          .Integer("eval_ticks", &S::eval_ticks, Closed(16, 100000), "",
                   "coarse rollout ticks over the maneuver for the cost")
          .DependentRange([](const S& s) { return Closed(2 * s.intervals, 100000); },
                          "[2 intervals, 100000]")
          .String("warm_start", &S::warm_start,
                  "the arm planner whose motion, run open loop, is the search's warm start; "
                  "\"none\" = from rest")
          .Rule(
              [](const S& s) -> std::string {
                if (s.warm_start == "none") return "";
                if (s.warm_start == "global") return "cannot be \"global\" itself";
                try {
                  if (FindPlanner(s.warm_start).compensated()) {
                    return "'" + s.warm_start +
                           "' is a compensated strategy; give an arm planner or \"none\"";
                  }
                } catch (const InputError& e) {
                  return e.what();
                }
                return "";
              },
              "an arm planner other than global, or \"none\"")
          .Table(
              "warm_settings", &S::warm_settings,
              [](const S& s) -> const SettingsSchema* {
                return s.warm_start == "none" ? nullptr : &FindPlanner(s.warm_start).settings();
              },
              "given with warm_start = \"none\"", "the settings of the warm_start planner",
              "settings of the warm-start planner (its [planners.<name>] keys)")
          .Choice("algorithm", &S::algorithm, algorithms,
                  "LM: Levenberg-Marquardt on the residuals; or an NLopt algorithm")
          .Number("initial_step", &S::initial_step, Above(0), "rad/s, m, rad",
                  "derivative-free algorithms' first step")
          .Bool("scaling", &S::scaling, "scale the variables by the Gauss-Newton Hessian diagonal")
          .Bool("free_orientation", &S::free_orientation,
                "free_path: offset the orientation rows too")
          .Integer("max_evals", &S::max_evals, Closed(1, 100000000), "",
                   "cost rollouts for the whole search")
          .Number("ftol_rel", &S::ftol_rel, AtLeast(0), "",
                  "relative f tolerance (LM: a step's decrease of J)")
          .Number("xtol_rel", &S::xtol_rel, AtLeast(0), "",
                  "relative x tolerance, in the scaled variables")
          .Number("fd_step", &S::fd_step, Above(0), "relative",
                  "forward-difference step, relative to max(1, |x_i|)")
          .Number("accel_weight", &S::accel_weight, AtLeast(0), "N^2 s^4 / rad^2",
                  "weight of |qdd_r|^2 in the integrand")
          .Number("friction_weight", &S::friction_weight, AtLeast(0), "s",
                  "the joints' friction term: each reversal costs the nominal friction's moment "
                  "for this long (realism only; 0 = none)")
          .Integers("redundant", &S::redundant,
                    "1-based redundant joints; [] = BestPartition on the model at the start");
  return declaration;
}

std::unique_ptr<Planner> MakeGlobalPlanner(const GlobalSettings& settings) {
  std::unique_ptr<Planner> warm;
  if (settings.warm_start != "none") {
    warm = FindPlanner(settings.warm_start).bind(settings.warm_settings)->MakePlanner();
    // the warm start on rns's SVD path: its rounding-level changes would move the search's
    // iterates, in mode "free_path" to another local optimum (docs/planning-cost.md, "global's
    // warm start on the QR")
    if (auto* rns = dynamic_cast<RnsPlanner*>(warm.get())) rns->set_exact_svd(true);
  }
  return std::make_unique<GlobalPlanner>(settings, std::move(warm));
}

// ---- the discretized problem ----------------------------------------------------------------

struct GlobalPlanner::Problem {
  Problem(double duration, int intervals) : spline(duration, intervals, kDegree) {}
  UniformBSpline spline;
  double T = 0, d = 0;  // maneuver, coarse tick
  int ticks = 0;        // coarse ticks over [0, T]
  int nb = 0;           // basis functions
  int nr = 0, rows = 0;
  int first = 2;                          // fixed coefficients at each end of the velocity splines
  int per_joint = 0, per_row = 0, n = 0;  // variables: per redundant joint, per free row, all
  std::vector<int> free_rows;             // task rows (0..rows-1) whose reference is offset
  optim::RolloutGrid grid;                // the coarse knots as the objective sees them
  // the basis functions' values (V) and first derivatives (D1) at the knots t_k = k d,
  // k = 0..ticks + 1 (the last one past T): column k, nb x (ticks + 2)
  Eigen::MatrixXd V, D1;
  // per variable: the first knot whose law it changes (its basis function's value or derivative
  // non-zero at k or k + 1); the rollout before that knot does not depend on it
  std::vector<int> first_knot;
  Eigen::VectorXd qd_r0;  // measured initial redundant velocities
  Eigen::VectorXd qpos0, qvel0;
};

namespace {

// The first knot k whose law variable v changes: its coefficient's basis function (or the
// function's derivative) non-zero at knot k or k + 1 (the law at knot k reads both); 0 when it
// is non-zero nowhere (no reuse).
template <typename P>
int FirstKnot(const P& pb, int v) {
  const int redundant_vars = pb.nr * pb.per_joint;
  const int c =
      v < redundant_vars ? pb.first + v % pb.per_joint : 3 + (v - redundant_vars) % pb.per_row;
  for (int k = 0; k <= pb.ticks; ++k) {
    if (pb.V(c, k) != 0 || pb.V(c, k + 1) != 0 || pb.D1(c, k) != 0 || pb.D1(c, k + 1) != 0) {
      return k;
    }
  }
  return 0;
}

}  // namespace

GlobalPlanner::GlobalPlanner(GlobalSettings settings, std::unique_ptr<Planner> warm)
    : settings_(std::move(settings)), warm_(std::move(warm)) {}

GlobalPlanner::~GlobalPlanner() = default;

void GlobalPlanner::Reset(const PlannerSetup& setup) {
  setup_ = setup;
  rollout_ = std::make_unique<KinematicRollout>(setup_);
  task_rows_ = TaskRows(setup_.task);
  const RolloutPoint& p0 = rollout_->Evaluate(0, setup_.qpos0, setup_.qvel0);
  partition_ = StartPartition(setup_, p0.task.A, settings_.redundant, "global", &partition_choice_);
  objective_ = std::make_unique<optim::ReactionObjective>(
      setup_, rollout_.get(), static_cast<int>(partition_.redundant.size()), settings_.accel_weight,
      settings_.friction_weight);
  problem_.reset();
  solved_ = false;
  result_ = Result();
  Cr_.resize(0, 0);
  Cd_.resize(0, 0);
}

// ---- rollout pieces -------------------------------------------------------------------------

void GlobalPlanner::Unpack(const Eigen::VectorXd& x, Eigen::MatrixXd* Cr,
                           Eigen::MatrixXd* Cd) const {
  // velocity splines: [qd_r(0), qd_r(0), x..., 0, 0] (continuity "acceleration") or
  // [qd_r(0), x..., 0] ("velocity"); offsets: [0, 0, 0, x..., 0, 0, 0]
  const Problem& p = *problem_;
  *Cr = Eigen::MatrixXd::Zero(p.nr, p.nb);
  for (int j = 0; j < p.nr; ++j) {
    for (int c = 0; c < p.first; ++c) (*Cr)(j, c) = p.qd_r0(j);
    Cr->row(j).segment(p.first, p.per_joint) = x.segment(j * p.per_joint, p.per_joint).transpose();
  }
  *Cd = Eigen::MatrixXd::Zero(p.rows, p.nb);
  for (size_t i = 0; i < p.free_rows.size() && p.per_row > 0; ++i) {
    Cd->row(p.free_rows[i]).segment(3, p.per_row) =
        x.segment(p.nr * p.per_joint + i * p.per_row, p.per_row).transpose();
  }
}

Eigen::VectorXd GlobalPlanner::Accelerations(const RolloutPoint& point,
                                             const Eigen::VectorXd& qdd_r,
                                             const Eigen::VectorXd& xdd) const {
  return PartitionedAccelerations(partition_, point.task.A, point.task.h, xdd, qdd_r);
}

Eigen::VectorXd GlobalPlanner::SplineAccelerations(
    const RolloutPoint& point, const Eigen::MatrixXd& Cr, const Eigen::MatrixXd& Cd,
    const Eigen::Ref<const Eigen::VectorXd>& basis, const Eigen::Ref<const Eigen::VectorXd>& rate,
    const Eigen::Ref<const Eigen::VectorXd>& rate_next,
    const Eigen::Ref<const Eigen::VectorXd>& basis_next, double d, Eigen::VectorXd* qdd_r,
    Eigen::VectorXd* delta) const {
  // the reference shifted by the offsets: xdd_cmd += delta'' + kd delta' + kp delta
  Eigen::VectorXd xdd = point.xdd_cmd;
  *delta = Eigen::VectorXd::Zero(task_rows_.size());
  if (problem_->per_row > 0) {
    *delta = Cd * basis;
    Eigen::VectorXd delta_rate = Cd * rate;
    Eigen::VectorXd delta_rate_next = Cd * rate_next;
    xdd += (delta_rate_next - delta_rate) / d + setup_.gains.kd * delta_rate +
           setup_.gains.kp * *delta;
  }
  // the redundant joints reach the velocity splines' value at t + d
  Eigen::VectorXd qd_r(Cr.rows());
  for (int c = 0; c < qd_r.size(); ++c) qd_r(c) = point.qd_a(partition_.redundant[c]);
  *qdd_r = (Cr * basis_next - qd_r) / d;
  return Accelerations(point, *qdd_r, xdd);
}

optim::TickLaw GlobalPlanner::SplineLaw(const Eigen::MatrixXd& Cr,
                                        const Eigen::MatrixXd& Cd) const {
  // the splines' velocity at the next knot reached from the current velocity; the offset
  // reference
  const Problem& pb = *problem_;
  return [this, &pb, &Cr, &Cd](const RolloutPoint& p, int k, optim::TickMotion* motion) {
    motion->qdd_a = SplineAccelerations(p, Cr, Cd, pb.V.col(k), pb.D1.col(k), pb.D1.col(k + 1),
                                        pb.V.col(k + 1), pb.d, &motion->qdd_r, &motion->offset);
  };
}

double GlobalPlanner::Cost(const Eigen::VectorXd& x, Eigen::VectorXd* residuals, bool record) {
  // the shared reaction objective with the spline law at every coarse knot; recorded for the
  // Jacobian at x
  ++evals_;
  const Problem& pb = *problem_;
  Eigen::MatrixXd Cr, Cd;
  Unpack(x, &Cr, &Cd);
  record = record && residuals;
  if (record) checkpoint_x_.resize(0);
  double f = objective_->Evaluate(pb.grid, pb.qpos0, pb.qvel0, SplineLaw(Cr, Cd), residuals,
                                  nullptr, record ? &checkpoints_ : nullptr);
  if (record && !optim::Failed(f)) checkpoint_x_ = x;
  return f;
}

double GlobalPlanner::CostFrom(const Eigen::VectorXd& x, int from, Eigen::VectorXd* residuals) {
  ++evals_;
  const Problem& pb = *problem_;
  Eigen::MatrixXd Cr, Cd;
  Unpack(x, &Cr, &Cd);
  return objective_->EvaluateFrom(pb.grid, checkpoints_, from, SplineLaw(Cr, Cd), residuals);
}

Eigen::MatrixXd GlobalPlanner::Jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& r,
                                        int active, bool reuse) {
  // forward differences along the first `active` variables, step relative to max(1, |x_i|);
  // when x's rollout is recorded, each perturbed one continues from it at the first knot its
  // variable reaches
  optim::FiniteDifference fd;
  fd.step = settings_.fd_step;
  const bool recorded = reuse && checkpoint_x_.size() == x.size() && checkpoint_x_ == x;
  optim::ColumnResidualFunction f = [this, recorded](const Eigen::VectorXd& xs, int i,
                                                     Eigen::VectorXd* rs) {
    return recorded ? CostFrom(xs, problem_->first_knot[i], rs) : Cost(xs, rs, false);
  };
  return optim::ForwardDifferenceJacobianByColumn(f, x, r, fd, active);
}

Eigen::MatrixXd GlobalPlanner::ResidualJacobian(const Eigen::VectorXd& x, bool reuse) {
  Eigen::VectorXd r;
  if (optim::Failed(Cost(x, &r))) return Eigen::MatrixXd();
  return Jacobian(x, r, problem_->n, reuse);
}

// ---- search ---------------------------------------------------------------------------------

double GlobalPlanner::Objective(const double* y_data, double* grad) {
  const int n = active_;
  // the rollout budget, and stop requests (SIGINT / SIGTERM), end the search
  if (evals_ >= settings_.max_evals || StopSignal()) {
    budget_hit_ = evals_ >= settings_.max_evals;
    if (solver_) solver_->ForceStop();
    if (grad) std::fill(grad, grad + n, 0.0);
    return best_cost_;
  }
  Eigen::Map<const Eigen::VectorXd> y(y_data, n);
  Eigen::VectorXd x = x0_;
  x.head(n) += y.cwiseQuotient(scale_);
  double f = 0;
  Eigen::VectorXd gx, r;
  if (y.isZero(0) && start_gradient_.size() == n) {
    // the start: its cost and gradient are known (NLopt always begins there)
    f = start_cost_;
    gx = start_gradient_;
  } else {
    f = Cost(x, grad ? &r : nullptr);
    if (grad && !optim::Failed(f)) gx = 2 * Jacobian(x, r, n).transpose() * r;
  }
  if (f < best_cost_) {
    best_cost_ = f;
    best_y_ = x.head(n) - x0_.head(n);
    // its evaluation, to serve it again (RunStages, Solve) when the solution is this point
    best_x_.resize(0);
    if (r.size() > 0 && gx.size() == n) {
      best_x_ = x;
      best_r_ = std::move(r);
      best_gradient_ = gx;
      best_record_ = checkpoints_;  // x's (the Jacobian's rollouts do not record)
    }
  }
  ++iterations_;
  double gradient_norm = std::numeric_limits<double>::quiet_NaN();
  if (grad) {
    Eigen::Map<Eigen::VectorXd> g(grad, n);
    if (optim::Failed(f)) {
      g.setZero();
    } else {
      g = gx.cwiseQuotient(scale_);  // d/dy = (d/dx) / scale
      gradient_norm = gx.norm();
    }
  }
  observer_.Report(iterations_, evals_, f, gradient_norm);
  return f;
}

Eigen::VectorXd GlobalPlanner::WarmStart() {
  // the warm-start planner open loop on the rollout (it never reports iterations here)
  const Problem& pb = *problem_;
  // at the search's coarse tick, where it is fitted (on the simulation tick it costs many more
  // rollout ticks for nearly the same start: docs/planning-cost.md)
  PlannerSetup setup = setup_;
  setup.on_iteration = nullptr;
  setup.sim_dt = pb.d;
  warm_->Reset(setup);
  KinematicRollout coarse(setup);
  Eigen::MatrixXd qd = PredictArmVelocities(*warm_, setup, &coarse, pb.T);
  if (!qd.allFinite()) throw RunError("non-finite predicted velocities");

  // least squares of the free velocity coefficients on the coarse knots
  Eigen::VectorXd x = Eigen::VectorXd::Zero(pb.n);
  if (pb.per_joint == 0) return x;
  Eigen::MatrixXd A = pb.V.block(pb.first, 0, pb.per_joint, pb.ticks + 1).transpose();
  auto qr = A.colPivHouseholderQr();
  const int last = static_cast<int>(qd.cols()) - 1;
  for (int j = 0; j < pb.nr; ++j) {
    Eigen::VectorXd target(pb.ticks + 1);
    for (int k = 0; k <= pb.ticks; ++k) {
      int tick = std::clamp(static_cast<int>(std::lround(k * pb.d / setup.sim_dt)), 0, last);
      target(k) =
          qd(partition_.redundant[j], tick) - pb.qd_r0(j) * pb.V.col(k).head(pb.first).sum();
    }
    x.segment(j * pb.per_joint, pb.per_joint) = qr.solve(target);
  }
  return x;
}

void GlobalPlanner::ScaleVariables(const Eigen::MatrixXd& J) {
  // s_i = sqrt(H_ii), H = J^T J the Gauss-Newton Hessian (so J changes by about y_i^2 along
  // each y_i), floored at 1e-6 of the largest
  scale_ = Eigen::VectorXd::Ones(J.cols());
  if (!settings_.scaling) return;
  Eigen::VectorXd h = J.colwise().norm().transpose();
  const double floor = 1e-6 * std::max(h.maxCoeff(), 1e-300);
  scale_ = h.cwiseMax(floor);
}

int GlobalPlanner::Search(const Eigen::VectorXd& x, double f, const Eigen::MatrixXd& J,
                          const Eigen::VectorXd& r) {
  // NLopt on the first `active` variables, scaled: y = s (x - x0); the best point evaluated is
  // kept in best_y_
  const int active = static_cast<int>(J.cols());
  x0_ = x;
  active_ = active;
  ScaleVariables(J);
  best_cost_ = f;
  best_y_ = Eigen::VectorXd::Zero(active);
  best_x_.resize(0);
  start_cost_ = f;
  start_gradient_ = 2 * J.transpose() * r;
  Eigen::VectorXd lower(active), upper(active);
  for (int i = 0; i < active; ++i) {
    lower(i) = (-kCoefficientBound - x(i)) * scale_(i);
    upper(i) = (kCoefficientBound - x(i)) * scale_(i);
  }
  if (settings_.algorithm == optim::kLevenbergMarquardt) {
    int status = LeastSquaresSearch(J, r, lower, upper);
    start_gradient_.resize(0);
    if (budget_hit_) status = optim::kNloptMaxevalReached;
    return status;
  }
  optim::NloptSolver solver(settings_.algorithm, active);
  solver.SetBounds(std::vector<double>(lower.data(), lower.data() + active),
                   std::vector<double>(upper.data(), upper.data() + active));
  solver.SetFtolRel(settings_.ftol_rel);
  solver.SetXtolRel(settings_.xtol_rel);
  Eigen::VectorXd step = settings_.initial_step * scale_;
  solver.SetInitialStep(std::vector<double>(step.data(), step.data() + step.size()));
  solver_ = &solver;
  std::vector<double> y(active, 0.0);
  double fmin = 0;
  int status =
      solver.Minimize([this](const double* yp, double* g) { return Objective(yp, g); }, &y, &fmin);
  solver_ = nullptr;
  start_gradient_.resize(0);
  // the budget (counted in rollouts, not NLopt calls) reads as NLopt's own limit
  if (budget_hit_) status = optim::kNloptMaxevalReached;
  return status;
}

int GlobalPlanner::LeastSquaresSearch(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                      const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const int n = active_;
  const Eigen::VectorXd inverse_scale = scale_.cwiseInverse();
  optim::LeastSquaresOptions options;
  options.max_evals = 1 << 30;  // the budget is the planner's own (evals_, below)
  options.ftol_rel = settings_.ftol_rel;
  options.xtol_rel = settings_.xtol_rel;
  options.lower = lower;
  options.upper = upper;
  auto point = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd x = x0_;
    x.head(n) += y.cwiseQuotient(scale_);
    return x;
  };
  auto out_of_budget = [&] {
    budget_hit_ = budget_hit_ || evals_ >= settings_.max_evals;
    return budget_hit_ || StopSignal();
  };
  // r(y), the best point kept as Objective keeps it (its gradient filled in by the Jacobian)
  double last_cost = start_cost_;
  optim::ResidualFunction residuals = [&](const Eigen::VectorXd& y, Eigen::VectorXd* ry) {
    if (y.isZero(0)) {  // the start: known
      *ry = r;
      return start_cost_;
    }
    if (out_of_budget()) return optim::kFailedEvaluation;  // rejected: LM ends
    const Eigen::VectorXd x = point(y);
    const double f = Cost(x, ry);
    last_cost = f;
    if (f < best_cost_) {
      best_cost_ = f;
      best_y_ = x.head(n) - x0_.head(n);
      best_x_.resize(0);
    }
    return f;
  };
  // dr/dy = dr/dx diag(1 / s) at the point LM has just accepted (its rollout is the last one
  // recorded, so every column continues from it)
  optim::JacobianFunction jacobian = [&](const Eigen::VectorXd& y, const Eigen::VectorXd& ry) {
    if (y.isZero(0)) return Eigen::MatrixXd(J * inverse_scale.asDiagonal());
    if (out_of_budget()) return Eigen::MatrixXd(Eigen::MatrixXd::Zero(ry.size(), n));
    const Eigen::VectorXd x = point(y);
    const Eigen::MatrixXd Jx = Jacobian(x, ry, n);
    const Eigen::VectorXd gradient = 2 * Jx.transpose() * ry;
    if (best_x_.size() == 0 && best_y_ == x.head(n) - x0_.head(n)) {
      best_x_ = x;
      best_r_ = ry;
      best_gradient_ = gradient;
      best_record_ = checkpoints_;
    }
    // an iteration is an accepted step: one convergence row each (its cost, evaluated last,
    // and gradient)
    observer_.Report(++iterations_, evals_, last_cost, gradient.norm());
    return Eigen::MatrixXd(Jx * inverse_scale.asDiagonal());
  };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  return optim::LevenbergMarquardt(residuals, jacobian, &y, options).status;
}

void GlobalPlanner::MakeProblem(const PlannerState& state) {
  // the coarse knots, the basis there, the variables and the fixed coefficients
  problem_ = std::make_unique<Problem>(setup_.path->duration(), settings_.intervals);
  Problem& pb = *problem_;
  pb.T = setup_.path->duration();
  pb.ticks = settings_.eval_ticks;
  pb.d = pb.T / pb.ticks;
  pb.grid.t0 = 0;
  pb.grid.t_end = pb.T;
  pb.grid.ticks = pb.ticks;
  pb.grid.dt = pb.d;
  pb.nb = pb.spline.size();
  pb.nr = static_cast<int>(partition_.redundant.size());
  pb.rows = static_cast<int>(task_rows_.size());
  pb.first = settings_.continuity == GlobalContinuity::kAcceleration ? 2 : 1;
  pb.per_joint = pb.nb - 2 * pb.first;
  pb.per_row = settings_.mode == GlobalMode::kFreePath ? pb.nb - 6 : 0;
  for (int r = 0; r < pb.rows && pb.per_row > 0; ++r) {
    if (task_rows_[r] < 3 || settings_.free_orientation) pb.free_rows.push_back(r);
  }
  pb.n = pb.nr * pb.per_joint + static_cast<int>(pb.free_rows.size()) * pb.per_row;
  pb.V.resize(pb.nb, pb.ticks + 2);
  pb.D1.resize(pb.nb, pb.ticks + 2);
  for (int k = 0; k <= pb.ticks + 1; ++k) {
    pb.V.col(k) = pb.spline.Basis(k * pb.d);
    pb.D1.col(k) = pb.spline.Basis(k * pb.d, 1);
  }
  pb.first_knot.assign(pb.n, 0);
  for (int v = 0; v < pb.n; ++v) pb.first_knot[v] = FirstKnot(pb, v);
  checkpoint_x_.resize(0);
  pb.qpos0 = state.qpos;
  pb.qvel0 = state.qvel;
  pb.qd_r0.resize(pb.nr);
  for (int j = 0; j < pb.nr; ++j) {
    pb.qd_r0(j) = state.qvel(setup_.arm->dofs[partition_.redundant[j]]);
  }
  result_.variables = pb.n;
}

double GlobalPlanner::ChooseStart(Eigen::VectorXd* r) {
  // the better of the warm-start fit and rest, into x0_ (with its residuals r)
  Eigen::VectorXd rest = Eigen::VectorXd::Zero(problem_->n), r_fit;
  x0_ = rest;
  result_.start = "rest";
  result_.start_cost = Cost(rest, r);
  result_.warm_cost = std::numeric_limits<double>::quiet_NaN();
  if (!warm_) return result_.start_cost;
  double t = optim::SteadySeconds();
  // rest's record, kept for the Jacobian there unless the fit wins
  optim::RolloutCheckpoints rest_record = checkpoints_;
  Eigen::VectorXd rest_x = checkpoint_x_;
  try {
    Eigen::VectorXd fit = WarmStart();
    result_.warm_cost = Cost(fit, &r_fit);
    if (result_.warm_cost < result_.start_cost) {
      x0_ = fit;
      *r = r_fit;
      result_.start = "warm";
      result_.start_cost = result_.warm_cost;
    }
  } catch (const RunError& e) {  // its InputErrors are bad input, as for the planner itself
    result_.warm_failure = e.what();
  }
  if (result_.start == "rest") {
    checkpoints_ = std::move(rest_record);
    checkpoint_x_ = std::move(rest_x);
  }
  result_.warm_s = optim::SteadySeconds() - t;
  return result_.start_cost;
}

bool GlobalPlanner::Recall(const Eigen::VectorXd& x, Eigen::VectorXd* r) {
  // the search's best point, bit for bit (x0_ + (x - x0_) need not be x): served from memory,
  // counted as an evaluation as before
  if (best_x_.size() != x.size() || best_x_ != x) return false;
  ++evals_;
  *r = best_r_;
  checkpoints_ = best_record_;
  checkpoint_x_ = x;
  return true;
}

int GlobalPlanner::RunStages(Eigen::VectorXd* x, double* f, Eigen::VectorXd* r, Eigen::MatrixXd J) {
  // free path: the redundant motion alone first, then everything from there (the path-specified
  // optimum is a point of the free-path problem, so the second stage can only improve on it)
  const Problem& pb = *problem_;
  const int n = pb.n;
  const int redundant_vars = pb.nr * pb.per_joint;
  std::vector<int> stages = {n};
  if (pb.per_row > 0 && redundant_vars > 0) stages = {redundant_vars, n};
  int status = 0;
  for (size_t s = 0; s < stages.size() && n > 0 && !optim::Failed(*f); ++s) {
    if (s > 0) J = Jacobian(*x, *r, n);
    if (evals_ >= settings_.max_evals || StopSignal()) break;
    observer_.set_stage(static_cast<int>(s) + 1);
    status = Search(*x, *f, J.leftCols(stages[s]), *r);
    *x = x0_;
    x->head(stages[s]) += best_y_;  // best_y_ holds x - x0 (unscaled)
    *f = Recall(*x, r) ? best_cost_ : Cost(*x, r);
  }
  return status;
}

void GlobalPlanner::Solve(const PlannerState& state) {
  if (state.time > 1e-9) {
    throw RunError(
        fmt::format("global: the first plan must start the maneuver (t = 0), not {}", state.time));
  }
  observer_.Begin(setup_.on_iteration, 0);
  evals_ = 0;
  iterations_ = 0;
  budget_hit_ = false;
  MakeProblem(state);
  const int n = problem_->n;

  // the start and its gradient
  Eigen::VectorXd r;
  double f = ChooseStart(&r);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(r.size(), n);
  if (n > 0 && !optim::Failed(f)) J = Jacobian(x0_, r, n);
  result_.start_gradient_norm = (2 * J.transpose() * r).norm();
  observer_.Report(0, evals_, f, result_.start_gradient_norm);

  // the search, and the gradient at the solution
  Eigen::VectorXd x = x0_;
  result_.status = RunStages(&x, &f, &r, J);
  result_.cost = f;
  if (n > 0 && !optim::Failed(f) && best_x_.size() == n && best_x_ == x &&
      best_gradient_.size() == n) {
    evals_ += n;  // its Jacobian's columns, evaluated in the search
    result_.gradient_norm = best_gradient_.norm();
  } else {
    result_.gradient_norm =
        n > 0 && !optim::Failed(f) ? (2 * Jacobian(x, r, n).transpose() * r).norm() : 0;
  }
  result_.evals = evals_;
  result_.iterations = iterations_;
  observer_.Report(iterations_ + 1, evals_, result_.cost, result_.gradient_norm);
  if (optim::Failed(result_.cost)) {
    throw RunError(fmt::format(
        "global: no motion along the path could be evaluated (redundant joints {}; A_n singular "
        "or the path lost by {} m)",
        OneBased(partition_.redundant), optim::kLostPath));
  }
  Unpack(x, &Cr_, &Cd_);
  result_.search_s = observer_.elapsed();
}

// ---- planning -------------------------------------------------------------------------------

void GlobalPlanner::Plan(const PlannerState& state, JointPlan* plan) {
  if (!solved_) {
    Solve(state);
    solved_ = true;
  }

  // the optimal splines at the simulation tick, from the measured state to the next step
  const Problem& pb = *problem_;
  const double dt = setup_.sim_dt;
  const int ticks = TicksUntil(state.time, setup_.NextStepBoundary(state.time), dt);
  plan->Reset(state.time, dt, setup_.arm->n());
  Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  rollout_->Run(
      state.time, ticks,
      [&](const RolloutPoint& p) {
        const UniformBSpline& s = pb.spline;
        Eigen::VectorXd qdd_r, delta;
        Eigen::VectorXd qdd =
            SplineAccelerations(p, Cr_, Cd_, s.Basis(p.t), s.Basis(p.t, 1), s.Basis(p.t + dt, 1),
                                s.Basis(p.t + dt), dt, &qdd_r, &delta);
        if (!qdd.allFinite()) {
          throw RunError(fmt::format(
              "global: non-finite accelerations at t = {} (A_n singular? redundant joints {})", p.t,
              OneBased(partition_.redundant)));
        }
        return qdd;
      },
      &qpos, &qvel, plan);
}

// ---- reporting ------------------------------------------------------------------------------

std::vector<std::string> GlobalPlanner::DiagnosticNames() const {
  // free path: the reference's offset from the straight line per task row (m or rad)
  static const char* kRow[6] = {"x", "y", "z", "rx", "ry", "rz"};
  std::vector<std::string> names;
  if (settings_.mode != GlobalMode::kFreePath) return names;
  for (int r : task_rows_) names.push_back(std::string("offset_") + kRow[r]);
  return names;
}

void GlobalPlanner::Diagnostics(double t, std::vector<double>* values) const {
  values->clear();
  if (settings_.mode != GlobalMode::kFreePath) return;
  if (!problem_ || Cd_.rows() == 0) {
    values->assign(task_rows_.size(), 0.0);
    return;
  }
  Eigen::VectorXd delta = Cd_ * problem_->spline.Basis(t);
  values->assign(delta.data(), delta.data() + delta.size());
}

std::vector<std::pair<std::string, std::string>> GlobalPlanner::Info() const {
  auto number = [](double v) { return fmt::format("{:.6g}", v); };
  std::vector<std::pair<std::string, std::string>> info = {
      {"mode", EnumName(kModeNames, settings_.mode)},
      {"free_orientation", settings_.free_orientation ? "true" : "false"},
      {"intervals", std::to_string(settings_.intervals)},
      {"continuity", EnumName(kContinuityNames, settings_.continuity)},
      {"eval_ticks", std::to_string(settings_.eval_ticks)},
      {"algorithm", settings_.algorithm},
      {"scaling", settings_.scaling ? "true" : "false"},
      {"accel_weight", number(settings_.accel_weight)},
      {"friction_weight", number(settings_.friction_weight)},
      {"redundant", fmt::format("{}", OneBased(partition_.redundant))},
      {"redundant_choice", partition_choice_},
      {"warm_start", settings_.warm_start},
  };
  if (solved_) {
    info.insert(info.end(), {
                                {"variables", std::to_string(result_.variables)},
                                {"start", result_.start},
                                {"warm_start_cost",
                                 std::isnan(result_.warm_cost) ? "-" : number(result_.warm_cost)},
                                {"converged", result_.status == optim::kNloptFtolReached ||
                                                      result_.status == optim::kNloptXtolReached
                                                  ? "true"
                                                  : "false"},
                                {"start_cost", number(result_.start_cost)},
                                {"predicted_cost", number(result_.cost)},
                                {"nlopt_status", std::to_string(result_.status)},
                                {"iterations", std::to_string(result_.iterations)},
                                {"evals", std::to_string(result_.evals)},
                                {"search_s", number(result_.search_s)},
                                {"warm_start_s", number(result_.warm_s)},
                                {"start_gradient_norm", number(result_.start_gradient_norm)},
                                {"gradient_norm", number(result_.gradient_norm)},
                            });
    if (!result_.warm_failure.empty()) info.push_back({"warm_start_failure", result_.warm_failure});
  }
  return info;
}

}  // namespace basereact

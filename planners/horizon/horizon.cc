#include "planners/horizon/horizon.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "optim/least_squares.h"
#include "optim/nlopt_solver.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "sys/errors.h"

namespace basereact {
namespace {

// Fewest coarse ticks per knot interval of the profile in the cost rollouts.
constexpr int kTicksPerSegment = 4;

// Self-motion damping of the minimum-norm motion a cold start may begin from (1/s).
constexpr double kStartDamping = 20;

// Warm and cold starts stay this far inside the bounds.
constexpr double kStartMargin = 0.99;

}  // namespace

const SettingsDeclaration<HorizonSettings>& HorizonSettings::Declaration() {
  using S = HorizonSettings;
  const std::vector<std::string> algorithms = optim::LeastSquaresOrNloptNames();
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("horizon")
          .Integer("horizon_steps", &S::horizon_steps, Closed(0, 1000000), "planner steps",
                   "look-ahead; 0 = the rest of the maneuver")
          .Integer("knots", &S::knots, Closed(3, 50), "",
                   "control values of each redundant qdd_r(t) over the horizon")
          .Integer("eval_substeps", &S::eval_substeps, Closed(1, 1000), "",
                   "coarse ticks per planner step in the cost rollouts")
          .Choice("algorithm", &S::algorithm, algorithms,
                  "LM (Levenberg-Marquardt on the wrench residuals) or an NLopt local algorithm")
          .Integer("max_evals", &S::max_evals, Closed(1, 1000000), "",
                   "cost evaluations per planning call (warm start)")
          .Integer("first_max_evals", &S::first_max_evals, Closed(1, 1000000), "",
                   "cost evaluations of the first call (cold start)")
          .Number("xtol_rel", &S::xtol_rel, Above(0), "",
                  "stop when a step moves z by less than this relative amount")
          .Number("ftol_rel", &S::ftol_rel, Above(0), "",
                  "stop when a step lowers J by less than this relative amount")
          .Number("initial_step", &S::initial_step, Above(0), "rad/s^2",
                  "NLopt's initial step (cold start); LM ignores it")
          .Number("warm_step", &S::warm_step, Above(0), "rad/s^2", "the same for warm starts")
          .Number("accel_bound", &S::accel_bound, Above(0), "rad/s^2", "|z_k| <= accel_bound")
          .Rule(
              [](const S& s) -> std::string {
                return s.initial_step >= s.accel_bound || s.warm_step >= s.accel_bound
                           ? "must exceed initial_step and warm_step"
                           : "";
              },
              "> initial_step and > warm_step")
          .Number("fd_step", &S::fd_step, Above(0), "rad/s^2",
                  "forward-difference step (relative to |z_k| above 1)")
          .Integer("broyden_updates", &S::broyden_updates, Closed(0, 1000), "",
                   "LM: steps in a row on a Broyden-updated Jacobian before forward differences "
                   "again; 0 = none")
          .Number("accel_weight", &S::accel_weight, AtLeast(0), "N^2 s^4 / rad^2",
                  "weight of |qdd_r|^2 next to G in the integrand")
          .Number("friction_weight", &S::friction_weight, AtLeast(0), "s",
                  "the joints' friction term: each reversal costs the nominal friction's moment "
                  "for this long (realism only; 0 = none)")
          .Bool("continuous", &S::continuous,
                "c_0 = the previous plan's qdd_r(t_i): no acceleration jump at replanning")
          .Integers("redundant", &S::redundant,
                    "1-based redundant joints; [] = BestPartition on the model at the start");
  return declaration;
}

// ---- profile ------------------------------------------------------------------------------

Eigen::VectorXd HorizonPlanner::Profile::VelocityChange(double t) const {
  // whole segments (trapezoids), then the part of the segment t falls in
  const int K = static_cast<int>(c.cols());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(c.rows());
  double tau = std::clamp(t - t0, 0.0, (K - 1) * h);
  int s = std::min(static_cast<int>(tau / h), K - 2);
  for (int k = 0; k < s; ++k) v += 0.5 * h * (c.col(k) + c.col(k + 1));
  double u = tau - s * h;
  v += u * c.col(s) + (0.5 * u * u / h) * (c.col(s + 1) - c.col(s));
  return v;
}

Eigen::VectorXd HorizonPlanner::Profile::Mean(double t, double dt) const {
  return (VelocityChange(t + dt) - VelocityChange(t)) / dt;
}

Eigen::VectorXd HorizonPlanner::Profile::At(double t) const {
  const int K = static_cast<int>(c.cols());
  double tau = t - t0;
  if (tau < 0 || tau > (K - 1) * h) return Eigen::VectorXd::Zero(c.rows());
  int s = std::min(static_cast<int>(tau / h), K - 2);
  double u = (tau - s * h) / h;
  return (1 - u) * c.col(s) + u * c.col(s + 1);
}

// ---- reset --------------------------------------------------------------------------------

void HorizonPlanner::Reset(const PlannerSetup& setup) {
  setup_ = setup;
  rollout_ = std::make_unique<KinematicRollout>(setup_);
  task_rows_ = TaskRows(setup_.task);
  rows_ = static_cast<int>(task_rows_.size());

  // the partition at the initial state
  const RolloutPoint& p0 = rollout_->Evaluate(0, setup_.qpos0, setup_.qvel0);
  partition_ =
      StartPartition(setup_, p0.task.A, settings_.redundant, "horizon", &partition_choice_);
  objective_ = std::make_unique<optim::ReactionObjective>(
      setup_, rollout_.get(), static_cast<int>(partition_.redundant.size()), settings_.accel_weight,
      settings_.friction_weight);

  have_previous_ = false;
  status_ = evals_ = 0;
  horizon_cost_ = 0;
  total_evals_ = 0;
  total_eval_s_ = 0;
}

// ---- rollout pieces -----------------------------------------------------------------------

Eigen::VectorXd HorizonPlanner::Accelerations(const RolloutPoint& point,
                                              const Eigen::VectorXd& qdd_r) const {
  return PartitionedAccelerations(partition_, point.task.A, point.task.h, point.xdd_cmd, qdd_r);
}

HorizonPlanner::Profile HorizonPlanner::MakeProfile(const Problem& problem, const double* z) const {
  // the first knot fixed or free, x = x_p + N z per joint on the free ones, the last at zero
  const int K = problem.K;
  const int nr = static_cast<int>(partition_.redundant.size());
  const int f = problem.first, nx = K - 1 - f, m = problem.m;
  Profile p;
  p.t0 = problem.t_i;
  p.h = (problem.t_h - problem.t_i) / (K - 1);
  p.c = Eigen::MatrixXd::Zero(nr, K);
  for (int j = 0; j < nr; ++j) {
    Eigen::Map<const Eigen::VectorXd> zj(z + j * m, m);
    if (f == 1) p.c(j, 0) = problem.c0(j);
    p.c.row(j).segment(f, nx) = (problem.x_p.segment(j * nx, nx) + problem.N * zj).transpose();
  }
  return p;
}

double HorizonPlanner::Cost(const Problem& problem, const double* z, Eigen::VectorXd* residuals) {
  // the shared reaction objective with the profile's mean acceleration over each coarse tick
  auto start = std::chrono::steady_clock::now();
  ++evals_;
  const Profile profile = MakeProfile(problem, z);
  const double dt = problem.grid.dt;
  auto law = [&](const RolloutPoint& p, int /*k*/, optim::TickMotion* motion) {
    motion->qdd_r = profile.Mean(p.t, dt);
    motion->qdd_a = Accelerations(p, motion->qdd_r);
  };
  double g_integral = 0;
  double cost = objective_->Evaluate(problem.grid, problem.state->qpos, problem.state->qvel, law,
                                     residuals, &g_integral);
  total_eval_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (cost < best_cost_) {
    best_cost_ = cost;
    best_g_ = g_integral;
    best_z_.assign(z, z + best_z_.size());
  }
  return cost;
}

int HorizonPlanner::LeastSquares(const Problem& problem, const std::vector<double>& z, int budget) {
  // Levenberg-Marquardt on the residuals r(z) (cost = |r|^2), forward-difference Jacobian
  optim::LeastSquaresOptions options;
  options.max_evals = budget;
  options.ftol_rel = settings_.ftol_rel;
  options.xtol_rel = settings_.xtol_rel;
  options.bound = settings_.accel_bound;
  options.fd.step = settings_.fd_step;
  options.broyden_updates = settings_.broyden_updates;
  optim::ResidualFunction residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    return Cost(problem, x.data(), r);
  };
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(z.data(), z.size());
  optim::LeastSquaresResult result = least_squares_ == LeastSquaresMethod::kEigen
                                         ? optim::EigenLevenbergMarquardt(residuals, &x, options)
                                         : optim::LevenbergMarquardt(residuals, &x, options);
  return result.status;
}

int HorizonPlanner::NloptSearch(const Problem& problem, const std::vector<double>& z, int budget,
                                bool warm) {
  // NLopt by name; LD_* algorithms get forward differences of J (n + 1 evaluations per call)
  const int n = static_cast<int>(z.size());
  const bool gradient = optim::NeedsGradient(settings_.algorithm);
  optim::NloptSolver solver(settings_.algorithm, n);
  solver.SetBounds(-settings_.accel_bound, settings_.accel_bound);
  solver.SetMaxEvals(gradient ? std::max(1, budget / (n + 1)) : budget);
  solver.SetXtolRel(settings_.xtol_rel);
  solver.SetFtolRel(settings_.ftol_rel);
  solver.SetInitialStep(warm ? settings_.warm_step : settings_.initial_step);
  optim::FiniteDifference fd;
  fd.step = settings_.fd_step;
  optim::ResidualFunction value = [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    double f = Cost(problem, x.data());
    *r = Eigen::VectorXd::Constant(1, f);
    return f;
  };
  auto objective = [&](const double* zp, double* grad) {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(zp, n), r;
    double f = value(x, &r);
    if (grad && !optim::Failed(f)) {
      Eigen::Map<Eigen::VectorXd>(grad, n) = ForwardDifferenceJacobian(value, x, r, fd).row(0);
    }
    return f;
  };
  std::vector<double> x = z;
  double fmin = 0;
  return solver.Minimize(objective, &x, &fmin);
}

std::vector<double> HorizonPlanner::MinimumNormStart(const Problem& problem) {
  // the minimum-norm law with self-motion damping (the pseudoinverse baseline's) rolled out over
  // the horizon, its redundant accelerations recorded per coarse tick
  const int K = problem.K;
  const int nr = static_cast<int>(partition_.redundant.size());
  const int ticks = problem.grid.ticks;
  const double dt = problem.grid.dt;
  std::vector<int> free = FreeJoints(setup_);
  Eigen::MatrixXd Q(ticks, nr);
  int k = 0;
  auto law = [&](const RolloutPoint& p) {
    Eigen::VectorXd qdd = MinimumNormAcceleration(p, free, kStartDamping);
    for (int c = 0; c < nr; ++c) Q(k, c) = qdd(partition_.redundant[c]);
    ++k;
    return qdd;
  };
  std::vector<double> z(nr * problem.m, 0.0);
  if (problem.m == 0) return z;
  try {
    Eigen::VectorXd qpos = problem.state->qpos, qvel = problem.state->qvel;
    rollout_->Run(problem.t_i, ticks, law, &qpos, &qvel, nullptr, dt);
  } catch (...) {  // a failed minimum-norm rollout: start from rest
    return z;
  }
  if (!Q.allFinite()) return z;

  // least-squares fit of the profile's tick means, which are linear in the knot values
  Eigen::MatrixXd S(ticks, K);
  Profile unit;
  unit.t0 = problem.t_i;
  unit.h = (problem.t_h - problem.t_i) / (K - 1);
  for (int m = 0; m < K; ++m) {
    unit.c = Eigen::MatrixXd::Zero(1, K);
    unit.c(0, m) = 1;
    for (int t = 0; t < ticks; ++t) S(t, m) = unit.Mean(problem.t_i + t * dt, dt)(0);
  }
  const int f = problem.first, nx = K - 1 - f;
  Eigen::MatrixXd Sx = S.middleCols(f, nx);
  auto qr = (Sx * problem.N).colPivHouseholderQr();
  const double bound = kStartMargin * settings_.accel_bound;
  for (int j = 0; j < nr; ++j) {
    Eigen::VectorXd target = Q.col(j) - Sx * problem.x_p.segment(j * nx, nx);
    if (f == 1) target -= S.col(0) * problem.c0(j);
    Eigen::VectorXd zj = qr.solve(target);
    for (int i = 0; i < problem.m; ++i) z[j * problem.m + i] = std::clamp(zj(i), -bound, bound);
  }
  return z;
}

// ---- planning -----------------------------------------------------------------------------

void HorizonPlanner::PlanHold(const PlannerState& state, JointPlan* plan) {
  // uniform deceleration of the redundant joints to rest at the next step boundary
  const int nr = static_cast<int>(partition_.redundant.size());
  int ticks = TicksUntil(state.time, setup_.NextStepBoundary(state.time), setup_.sim_dt);
  Eigen::VectorXd qdd_r(nr);
  for (int c = 0; c < nr; ++c) {
    qdd_r(c) = -state.qvel(setup_.arm->dofs[partition_.redundant[c]]) / (ticks * setup_.sim_dt);
  }
  plan->Reset(state.time, setup_.sim_dt, setup_.arm->n());
  Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  rollout_->Run(
      state.time, ticks, [&](const RolloutPoint& p) { return Accelerations(p, qdd_r); }, &qpos,
      &qvel, plan);
  status_ = evals_ = 0;
  horizon_cost_ = 0;
  have_previous_ = false;
}

HorizonPlanner::Problem HorizonPlanner::MakeProblem(const PlannerState& state) const {
  // the horizon and its coarse ticks: eval_substeps per step, but at least kTicksPerSegment per
  // knot interval (a short horizon's fine profile must be resolved, or the search exploits what
  // the coarse ticks miss), and no finer than the simulation tick
  const double T = setup_.path->duration();
  const double step = setup_.StepLength();
  const double t_i = state.time;
  Problem problem;
  problem.state = &state;
  problem.t_i = t_i;
  problem.t_h =
      settings_.horizon_steps == 0 ? T : std::min(T, t_i + settings_.horizon_steps * step);
  if (problem.t_h < setup_.NextStepBoundary(t_i))
    problem.t_h = std::min(T, setup_.NextStepBoundary(t_i));
  const int K = problem.K = settings_.knots;
  int ticks = std::max(TicksUntil(t_i, problem.t_h, step / settings_.eval_substeps),
                       kTicksPerSegment * (K - 1));
  ticks = std::min(ticks, TicksUntil(t_i, problem.t_h, setup_.sim_dt));
  problem.grid.t0 = t_i;
  problem.grid.t_end = problem.t_h;
  problem.grid.ticks = ticks;
  problem.grid.dt = (problem.t_h - t_i) / ticks;

  // the first knot: the acceleration planned for t_i (continuous; rest on a cold start), or free
  const int nr = static_cast<int>(partition_.redundant.size());
  const double h = (problem.t_h - t_i) / (K - 1);
  problem.first = settings_.continuous ? 1 : 0;
  problem.c0 = have_previous_ ? previous_.At(t_i) : Eigen::VectorXd::Zero(nr);
  const int f = problem.first, nx = K - 1 - f;
  problem.m = nx - 1;

  // the velocity condition on the free knots x = (c_f..c_{K-2}),
  //   w' x = -qd_r(t_i) - f h / 2 c_0   (w = h (1/2 if f = 0, 1, ..., 1)),
  // its null space N and minimum-norm solution x_p
  Eigen::VectorXd w = Eigen::VectorXd::Constant(nx, h);
  if (f == 0) w(0) = 0.5 * h;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(w);
  problem.N = Eigen::MatrixXd(qr.householderQ()).rightCols(problem.m);
  problem.x_p.resize(nr * nx);
  for (int j = 0; j < nr; ++j) {
    double qd_r = state.qvel(setup_.arm->dofs[partition_.redundant[j]]);
    double rhs = -qd_r - (f == 1 ? 0.5 * h * problem.c0(j) : 0.0);
    problem.x_p.segment(j * nx, nx) = rhs * w / w.squaredNorm();
  }
  return problem;
}

std::vector<double> HorizonPlanner::WarmStart(const Problem& problem) const {
  // the previous solution at the new knot times, projected onto the new velocity condition
  const int nr = static_cast<int>(partition_.redundant.size());
  const int f = problem.first, nx = problem.K - 1 - f;
  const double h = (problem.t_h - problem.t_i) / (problem.K - 1);
  const double bound = kStartMargin * settings_.accel_bound;
  std::vector<double> z(nr * problem.m, 0.0);
  for (int j = 0; j < nr; ++j) {
    Eigen::VectorXd x(nx);
    for (int k = 0; k < nx; ++k) x(k) = previous_.At(problem.t_i + (f + k) * h)(j);
    Eigen::VectorXd zj = problem.N.transpose() * (x - problem.x_p.segment(j * nx, nx));
    for (int k = 0; k < problem.m; ++k) z[j * problem.m + k] = std::clamp(zj(k), -bound, bound);
  }
  return z;
}

std::vector<double> HorizonPlanner::ColdStart(const Problem& problem) {
  // the better of rest (z = 0) and the fit of the minimum-norm motion
  const int n = static_cast<int>(partition_.redundant.size()) * problem.m;
  std::vector<double> rest(n, 0.0);
  std::vector<double> fit = MinimumNormStart(problem);
  return Cost(problem, fit.data()) < Cost(problem, rest.data()) ? fit : rest;
}

int HorizonPlanner::Search(const Problem& problem, const std::vector<double>& z, bool warm) {
  // LM or NLopt from z within the call's budget of cost evaluations (the start's included)
  const int budget = warm ? settings_.max_evals : settings_.first_max_evals;
  if (z.empty()) {  // the profile is determined: nothing to search
    Cost(problem, z.data());
    return optim::kNloptSuccess;
  }
  if (settings_.algorithm == optim::kLevenbergMarquardt)
    return LeastSquares(problem, z, budget - evals_);
  return NloptSearch(problem, z, budget, warm);
}

void HorizonPlanner::Restart(const Problem& problem) {
  // the previous plan fails from this state (it loses the path later in the horizon, as a sensed
  // state off the planned one can make it near a singular end): a cold search
  const int used = evals_;
  evals_ = 0;
  const std::vector<double> z = ColdStart(problem);
  status_ = Search(problem, z, false);
  evals_ += used;
}

void HorizonPlanner::Apply(const PlannerState& state, JointPlan* plan) {
  // the first planner step of the chosen profile at the simulation tick
  const double t_i = state.time;
  const double dt = setup_.sim_dt;
  int ticks = TicksUntil(t_i, setup_.NextStepBoundary(t_i), dt);
  plan->Reset(t_i, dt, setup_.arm->n());
  Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  const Profile& profile = previous_;
  rollout_->Run(
      t_i, ticks,
      [&](const RolloutPoint& p) {
        Eigen::VectorXd qdd = Accelerations(p, profile.Mean(p.t, dt));
        if (!qdd.allFinite()) {
          throw RunError(fmt::format(
              "horizon: non-finite accelerations at t = {} (A_n singular? redundant joints {})",
              p.t, OneBased(partition_.redundant)));
        }
        return qdd;
      },
      &qpos, &qvel, plan);
}

void HorizonPlanner::Plan(const PlannerState& state, JointPlan* plan) {
  const double T = setup_.path->duration();
  if (state.time >= T - 1e-6 * setup_.StepLength()) return PlanHold(state, plan);

  // the problem, its start (warm from the previous plan, or cold), the search, the best profile
  const Problem problem = MakeProblem(state);
  evals_ = 0;
  best_cost_ = std::numeric_limits<double>::infinity();
  const bool warm = have_previous_;
  best_z_.assign(partition_.redundant.size() * problem.m, 0.0);
  const std::vector<double> z = warm ? WarmStart(problem) : ColdStart(problem);
  status_ = Search(problem, z, warm);
  if (!std::isfinite(best_cost_)) Cost(problem, z.data());  // nothing evaluated: the start
  if (warm && optim::Failed(best_cost_)) Restart(problem);
  horizon_cost_ = best_g_;
  total_evals_ += evals_;
  previous_ = MakeProfile(problem, best_z_.data());
  have_previous_ = true;
  Apply(state, plan);
}

// ---- reporting ----------------------------------------------------------------------------

std::vector<std::string> HorizonPlanner::DiagnosticNames() const {
  return {"nlopt_status", "evals", "horizon_cost"};
}

void HorizonPlanner::Diagnostics(double /*t*/, std::vector<double>* values) const {
  *values = {static_cast<double>(status_), static_cast<double>(evals_), horizon_cost_};
}

std::vector<std::pair<std::string, std::string>> HorizonPlanner::Info() const {
  return {
      {"redundant_joints", fmt::format("{}", OneBased(partition_.redundant))},
      {"redundant_choice", partition_choice_},
      {"partition_sigma_min", fmt::format("{:.4g}", partition_.sigma_min)},
      {"horizon_steps", settings_.horizon_steps == 0 ? std::string("0 (rest of the maneuver)")
                                                     : std::to_string(settings_.horizon_steps)},
      {"knots", std::to_string(settings_.knots)},
      {"continuous", settings_.continuous ? "true" : "false"},
      {"eval_substeps", std::to_string(settings_.eval_substeps)},
      {"algorithm", settings_.algorithm},
      {"max_evals",
       fmt::format("{} (first call {})", settings_.max_evals, settings_.first_max_evals)},
      {"xtol_rel", fmt::format("{}", settings_.xtol_rel)},
      {"ftol_rel", fmt::format("{}", settings_.ftol_rel)},
      {"initial_step", fmt::format("{} (warm {})", settings_.initial_step, settings_.warm_step)},
      {"accel_bound", fmt::format("{}", settings_.accel_bound)},
      {"fd_step", fmt::format("{}", settings_.fd_step)},
      {"broyden_updates", std::to_string(settings_.broyden_updates)},
      {"accel_weight", fmt::format("{}", settings_.accel_weight)},
      {"friction_weight", fmt::format("{}", settings_.friction_weight)},
  };
}

}  // namespace basereact

#include "planners/horizon/horizon.h"

#include "planners/pseudoinverse/pseudoinverse.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "core/errors.h"
#include "core/reaction.h"
#include "core/reaction_model.h"

namespace basereact {
namespace {

// The search algorithms: "LM" (our Levenberg-Marquardt on the wrench residuals) and the local
// NLopt algorithms that need nothing but bounds (LD_* get forward-difference gradients).
constexpr const char* kLevenbergMarquardt = "LM";
const std::map<std::string, nlopt_algorithm>& NloptAlgorithms() {
  static const std::map<std::string, nlopt_algorithm> list = {
      {"LN_BOBYQA", NLOPT_LN_BOBYQA},
      {"LN_COBYLA", NLOPT_LN_COBYLA},
      {"LN_NEWUOA_BOUND", NLOPT_LN_NEWUOA_BOUND},
      {"LN_SBPLX", NLOPT_LN_SBPLX},
      {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD},
      {"LD_LBFGS", NLOPT_LD_LBFGS},
      {"LD_SLSQP", NLOPT_LD_SLSQP},
      {"LD_MMA", NLOPT_LD_MMA},
  };
  return list;
}

// A rollout that left the path or went non-finite.
struct RolloutFailed {};

// Cost of a failed rollout: large, finite, so that no algorithm breaks on it.
constexpr double kPenalty = 1e12;

// Fewest coarse ticks per knot interval of the profile in the cost rollouts.
constexpr int kTicksPerSegment = 4;

// Self-motion damping of the minimum-norm motion a cold start may begin from (1/s).
constexpr double kStartDamping = 20;

// Path error beyond which a candidate rollout counts as failed (m or rad).
constexpr double kLostPath = 0.01;

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

}  // namespace

const SettingsDeclaration<HorizonSettings>& HorizonSettings::Declaration() {
  using S = HorizonSettings;
  std::vector<std::string> algorithms = {kLevenbergMarquardt};
  for (const auto& [name, alg] : NloptAlgorithms()) algorithms.push_back(name);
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
          .Number("accel_weight", &S::accel_weight, AtLeast(0), "N^2 s^4 / rad^2",
                  "weight of |qdd_r|^2 next to G in the integrand")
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
  partition_ = StartPartition(setup_, p0.task.A, settings_.redundant, "horizon", &partition_choice_);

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
  auto start = std::chrono::steady_clock::now();
  ++evals_;
  Profile profile = MakeProfile(problem, z);
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  const double dt = problem.dt_c;
  const double sf = std::sqrt(setup_.w_force), sm = std::sqrt(setup_.w_moment);
  const int nr = static_cast<int>(partition_.redundant.size());
  const int per_tick = 6 + nr;
  const double sa = std::sqrt(settings_.accel_weight);
  if (residuals) residuals->setZero(per_tick * (problem.ticks + 1));

  // G at a point (trapezoid weight `weight`) with the profile's mean acceleration over the tick
  // starting there; the residuals are the weighted wrench components, cost = their squared norm
  int k = 0;
  double g_integral = 0;
  auto point_cost = [&](const RolloutPoint& p, double weight, Eigen::VectorXd* qdd_a) {
    for (int r : task_rows_) {
      if (!(std::abs(p.error(r)) < kLostPath)) throw RolloutFailed{};
    }
    if (!p.qd_a.allFinite()) throw RolloutFailed{};
    Eigen::VectorXd qdd_r = profile.Mean(p.t, dt);
    *qdd_a = Accelerations(p, qdd_r);
    if (!qdd_a->allFinite()) throw RolloutFailed{};
    Wrench w =
        ReactionAt(m, rollout_->scratch(), arm, FullAcceleration(m, arm, p.coupling, *qdd_a));
    if (residuals) {
      double s = std::sqrt(weight * dt);
      residuals->segment<3>(per_tick * k) = (s * sf) * w.force;
      residuals->segment<3>(per_tick * k + 3) = (s * sm) * w.moment;
      residuals->segment(per_tick * k + 6, nr) = (s * sa) * qdd_r;
    }
    ++k;
    double g = weight * ReactionCost(w, setup_.w_force, setup_.w_moment);
    g_integral += g;
    return g + weight * settings_.accel_weight * qdd_r.squaredNorm();
  };

  double cost = 0;
  try {
    // trapezoid: half weight at both ends of the horizon
    Eigen::VectorXd qpos = problem.state->qpos, qvel = problem.state->qvel;
    auto law = [&](const RolloutPoint& p) {
      Eigen::VectorXd qdd_a;
      cost += point_cost(p, k == 0 ? 0.5 : 1.0, &qdd_a);
      return qdd_a;
    };
    rollout_->Run(problem.t_i, problem.ticks, law, &qpos, &qvel, nullptr, dt);
    Eigen::VectorXd qdd_a;
    const RolloutPoint& end = rollout_->Evaluate(problem.t_h, qpos, qvel, dt);
    cost += point_cost(end, 0.5, &qdd_a);
    cost *= dt;
    g_integral *= dt;
    if (!std::isfinite(cost)) cost = kPenalty;
  } catch (const RolloutFailed&) {
    cost = kPenalty;
  } catch (...) {  // never let anything unwind through NLopt
    cost = kPenalty;
  }
  if (cost >= kPenalty && residuals)
    residuals->setConstant(std::sqrt(kPenalty / residuals->size()));
  total_eval_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (cost < best_cost_) {
    best_cost_ = cost;
    best_g_ = g_integral;
    best_z_.assign(z, z + best_z_.size());
  }
  return cost;
}

int HorizonPlanner::LeastSquares(const Problem& problem, std::vector<double>* z, int budget) {
  // Levenberg-Marquardt on the residuals r(z) (cost = |r|^2), forward-difference Jacobian
  const int n = static_cast<int>(z->size());
  const double bound = settings_.accel_bound;
  Eigen::Map<Eigen::VectorXd> x(z->data(), n);
  Eigen::VectorXd r, r_trial;
  double f = Cost(problem, x.data(), &r);
  if (f >= kPenalty) return NLOPT_FAILURE;
  double mu = 1e-3;
  Eigen::MatrixXd J(r.size(), n);
  Eigen::VectorXd xs(n);
  while (evals_ + n + 1 <= budget) {
    for (int i = 0; i < n; ++i) {
      double step = settings_.fd_step * std::max(1.0, std::abs(x(i)));
      xs = x;
      xs(i) += step;
      double fi = Cost(problem, xs.data(), &r_trial);
      // a failed neighbour: no information along i, the step will not move there
      J.col(i) =
          fi >= kPenalty ? Eigen::VectorXd::Zero(r.size()) : Eigen::VectorXd((r_trial - r) / step);
    }
    Eigen::VectorXd g = J.transpose() * r;
    Eigen::MatrixXd H = J.transpose() * J;
    bool accepted = false;
    double f_new = f;
    // damped Gauss-Newton steps until one lowers the cost (Marquardt's scaling by diag H)
    const double floor = 1e-12 * H.diagonal().maxCoeff() + 1e-300;
    while (evals_ < budget) {
      Eigen::MatrixXd A = H;
      A.diagonal() += mu * H.diagonal() + Eigen::VectorXd::Constant(n, floor);
      Eigen::VectorXd delta = -A.ldlt().solve(g);
      xs = (x + delta).cwiseMax(-bound).cwiseMin(bound);
      f_new = Cost(problem, xs.data(), &r_trial);
      if (f_new < f) {
        accepted = true;
        mu = std::max(mu / 3, 1e-9);
        break;
      }
      mu *= 4;
      if (mu > 1e8) break;
    }
    if (!accepted) return mu > 1e8 ? NLOPT_XTOL_REACHED : NLOPT_MAXEVAL_REACHED;
    double step_norm = (xs - x).norm();
    double decrease = f - f_new;
    x = xs;
    r = r_trial;
    f = f_new;
    if (decrease <= settings_.ftol_rel * f) return NLOPT_FTOL_REACHED;
    if (step_norm <= settings_.xtol_rel * (x.norm() + settings_.xtol_rel))
      return NLOPT_XTOL_REACHED;
  }
  return NLOPT_MAXEVAL_REACHED;
}

double HorizonPlanner::Objective(unsigned n, const double* z, double* grad, void* data) {
  // value, and forward differences when the algorithm asks for a gradient
  auto* self = static_cast<HorizonPlanner*>(data);
  const Problem& problem = *self->problem_;
  double f = self->Cost(problem, z);
  if (grad) {
    std::vector<double> zs(z, z + n);
    for (unsigned i = 0; i < n; ++i) {
      double step = self->settings_.fd_step * std::max(1.0, std::abs(z[i]));
      zs[i] = z[i] + step;
      grad[i] = (self->Cost(problem, zs.data()) - f) / step;
      zs[i] = z[i];
    }
  }
  return f;
}

std::vector<double> HorizonPlanner::MinimumNormStart(const Problem& problem) {
  // the minimum-norm law with self-motion damping (the pseudoinverse baseline's) rolled out over
  // the horizon, its redundant accelerations recorded per coarse tick
  const int K = problem.K;
  const int nr = static_cast<int>(partition_.redundant.size());
  std::vector<int> free = FreeJoints(setup_);
  Eigen::MatrixXd Q(problem.ticks, nr);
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
    rollout_->Run(problem.t_i, problem.ticks, law, &qpos, &qvel, nullptr, problem.dt_c);
  } catch (...) {  // a failed minimum-norm rollout: start from rest
    return z;
  }
  if (!Q.allFinite()) return z;

  // least-squares fit of the profile's tick means, which are linear in the knot values
  Eigen::MatrixXd S(problem.ticks, K);
  Profile unit;
  unit.t0 = problem.t_i;
  unit.h = (problem.t_h - problem.t_i) / (K - 1);
  for (int m = 0; m < K; ++m) {
    unit.c = Eigen::MatrixXd::Zero(1, K);
    unit.c(0, m) = 1;
    for (int t = 0; t < problem.ticks; ++t) {
      S(t, m) = unit.Mean(problem.t_i + t * problem.dt_c, problem.dt_c)(0);
    }
  }
  const int f = problem.first, nx = K - 1 - f;
  Eigen::MatrixXd Sx = S.middleCols(f, nx);
  auto qr = (Sx * problem.N).colPivHouseholderQr();
  for (int j = 0; j < nr; ++j) {
    Eigen::VectorXd target = Q.col(j) - Sx * problem.x_p.segment(j * nx, nx);
    if (f == 1) target -= S.col(0) * problem.c0(j);
    Eigen::VectorXd zj = qr.solve(target);
    for (int i = 0; i < problem.m; ++i) {
      z[j * problem.m + i] =
          std::clamp(zj(i), -0.99 * settings_.accel_bound, 0.99 * settings_.accel_bound);
    }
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

void HorizonPlanner::Plan(const PlannerState& state, JointPlan* plan) {
  const double T = setup_.path->duration();
  const double step = setup_.StepLength();
  const double t_i = state.time;
  if (t_i >= T - 1e-6 * step) return PlanHold(state, plan);

  // the horizon and its coarse ticks
  Problem problem;
  problem.state = &state;
  problem.t_i = t_i;
  problem.t_h =
      settings_.horizon_steps == 0 ? T : std::min(T, t_i + settings_.horizon_steps * step);
  if (problem.t_h < setup_.NextStepBoundary(t_i))
    problem.t_h = std::min(T, setup_.NextStepBoundary(t_i));
  const int K = problem.K = settings_.knots;
  // eval_substeps per step, but at least kTicksPerSegment per knot interval (a short horizon's
  // fine profile must be resolved, or the search exploits what the coarse ticks miss), and no
  // finer than the simulation tick
  problem.ticks = std::max(TicksUntil(t_i, problem.t_h, step / settings_.eval_substeps),
                           kTicksPerSegment * (K - 1));
  problem.ticks = std::min(problem.ticks, TicksUntil(t_i, problem.t_h, setup_.sim_dt));
  problem.dt_c = (problem.t_h - t_i) / problem.ticks;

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

  // start: the previous solution shifted to the new knots and projected; cold, the better of
  // rest (z = 0) and the fit of the minimum-norm motion
  problem_ = &problem;
  evals_ = 0;
  best_cost_ = std::numeric_limits<double>::infinity();
  const int n = nr * problem.m;
  std::vector<double> z(n, 0.0);
  best_z_ = z;
  const bool warm = have_previous_;
  if (!warm) {
    std::vector<double> fit = MinimumNormStart(problem);
    if (Cost(problem, fit.data()) < Cost(problem, z.data())) z = fit;
  } else {
    for (int j = 0; j < nr; ++j) {
      Eigen::VectorXd x(nx);
      for (int k = 0; k < nx; ++k) x(k) = previous_.At(t_i + (f + k) * h)(j);
      Eigen::VectorXd zj = problem.N.transpose() * (x - problem.x_p.segment(j * nx, nx));
      for (int k = 0; k < problem.m; ++k) {
        z[j * problem.m + k] =
            std::clamp(zj(k), -0.99 * settings_.accel_bound, 0.99 * settings_.accel_bound);
      }
    }
  }

  // search
  const bool lm = settings_.algorithm == kLevenbergMarquardt;
  const bool gradient = settings_.algorithm.rfind("LD_", 0) == 0;
  int budget = warm ? settings_.max_evals : settings_.first_max_evals;
  int result = NLOPT_FAILURE;
  if (n == 0) {  // the profile is determined: nothing to search
    Cost(problem, z.data());
    result = NLOPT_SUCCESS;
  } else if (lm) {
    std::vector<double> x = z;
    result = LeastSquares(problem, &x, budget);
  } else if (std::unique_ptr<nlopt_opt_s, OptDeleter> opt{
                 nlopt_create(NloptAlgorithms().at(settings_.algorithm), n)}) {
    std::vector<double> lower(n, -settings_.accel_bound), upper(n, settings_.accel_bound);
    nlopt_set_lower_bounds(opt.get(), lower.data());
    nlopt_set_upper_bounds(opt.get(), upper.data());
    nlopt_set_min_objective(opt.get(), &HorizonPlanner::Objective, this);
    nlopt_set_maxeval(opt.get(), gradient ? std::max(1, budget / (n + 1)) : budget);
    nlopt_set_xtol_rel(opt.get(), settings_.xtol_rel);
    nlopt_set_ftol_rel(opt.get(), settings_.ftol_rel);
    nlopt_set_initial_step1(opt.get(), warm ? settings_.warm_step : settings_.initial_step);
    std::vector<double> x = z;
    double fmin = 0;
    result = nlopt_optimize(opt.get(), x.data(), &fmin);
  }
  if (!std::isfinite(best_cost_)) Cost(problem, z.data());  // nothing evaluated: the start
  problem_ = nullptr;
  status_ = static_cast<int>(result);
  horizon_cost_ = best_g_;
  total_evals_ += evals_;
  previous_ = MakeProfile(problem, best_z_.data());
  have_previous_ = true;

  // apply the first step at the simulation tick
  int ticks = TicksUntil(t_i, setup_.NextStepBoundary(t_i), setup_.sim_dt);
  plan->Reset(t_i, setup_.sim_dt, setup_.arm->n());
  Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  const Profile& profile = previous_;
  const double dt = setup_.sim_dt;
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
      {"accel_weight", fmt::format("{}", settings_.accel_weight)},
  };
}

}  // namespace basereact

#include "planners/rns/rns.h"

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/reaction_model.h"
#include "model/redundancy.h"
#include "sys/errors.h"

namespace basereact {

const SettingsDeclaration<RnsSettings>& RnsSettings::Declaration() {
  using S = RnsSettings;
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("rns")
          .Number("damping", &S::damping, AtLeast(0), "N^2 s^4 / rad^2",
                  "lambda, weight of the stabilizer; 0 = the pure instantaneous optimum")
          .Number("gain", &S::gain, AtLeast(0), "1/s",
                  "k, rate at which the stabilizer damps the self-motion")
          .Number("rest_fraction", &S::rest_fraction, Closed(0, 1), "",
                  "share of the maneuver, at its end, over which lambda grows (the rest phase)")
          .Number("rest_boost", &S::rest_boost, AtLeast(0), "",
                  "lambda grows to damping * (1 + rest_boost) by the end")
          .Number("rest_rate", &S::rest_rate, AtLeast(0), "",
                  "in the rest phase k >= rest_rate / (time to go): the self-motion stops at T");
  return declaration;
}

void RnsPlanner::Reset(const PlannerSetup& setup) {
  setup_ = setup;
  rollout_ = std::make_unique<KinematicRollout>(setup_);
  free_ = FreeJoints(setup_);
  if (free_.size() < TaskRows(setup_.task).size()) {
    throw InputError("rns: fewer free joints than task coordinates");
  }
}

namespace {

// A^+ b and an orthonormal basis N of A's null space (A: rows x nf, rows <= nf) from a QR
// decomposition of A^T = [Q1 Q2] [R; 0]: A^+ b = Q1 R^-T b, N = Q2. False (and nothing written)
// unless A is clearly of full row rank, sigma_min >= 1/|R^-1|_F >= 1e-6 |A|_F: then JacobiSVD
// (threshold 1e-10) would find the same rank, and the caller uses it instead. The same
// quantities as the SVD's to rounding (N is another basis of the same space: the law's result
// does not depend on which). The Householder QR is written out on the small matrices (6 x 7 on
// example 6): Eigen's blocked, dynamic-size one and its householderQ cost several times more
// here (docs/planning-cost.md).
bool FullRankSplit(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd* x,
                   Eigen::MatrixXd* N) {
  const int rows = static_cast<int>(A.rows()), nf = static_cast<int>(A.cols());
  // per-thread buffers (no allocation per tick); M = A^T, overwritten by R (upper triangle) and
  // the reflectors' vectors below it (their first entries 1, not stored)
  thread_local Eigen::MatrixXd M, Q, R_inv;
  thread_local Eigen::VectorXd beta, y;
  M = A.transpose();
  beta.resize(rows);
  for (int j = 0; j < rows; ++j) {
    // H_j = I - beta_j v v^T, v = [1; M(j+1:, j) / v0], maps column j to alpha e_j
    double tail = 0;
    for (int i = j + 1; i < nf; ++i) tail += M(i, j) * M(i, j);
    beta(j) = 0;
    if (tail == 0) continue;
    const double a = M(j, j), norm = std::sqrt(a * a + tail);
    const double alpha = a <= 0 ? norm : -norm, v0 = a - alpha;  // no cancellation in v0
    for (int i = j + 1; i < nf; ++i) M(i, j) /= v0;
    beta(j) = -v0 / alpha;
    M(j, j) = alpha;
    for (int c = j + 1; c < rows; ++c) {
      double s = M(j, c);
      for (int i = j + 1; i < nf; ++i) s += M(i, j) * M(i, c);
      s *= beta(j);
      M(j, c) -= s;
      for (int i = j + 1; i < nf; ++i) M(i, c) -= s * M(i, j);
    }
  }
  // R^-1 by back substitution, column by column (a zero pivot makes it non-finite: refused)
  R_inv.setIdentity(rows, rows);
  for (int c = 0; c < rows; ++c) {
    for (int i = c; i >= 0; --i) {
      double s = R_inv(i, c);
      for (int k = i + 1; k <= c; ++k) s -= M(i, k) * R_inv(k, c);
      R_inv(i, c) = s / M(i, i);
    }
  }
  const double inv_norm = R_inv.norm();
  if (!std::isfinite(inv_norm) || !(1 >= 1e-6 * A.norm() * inv_norm)) return false;
  // Q = H_0 ... H_{rows-1}, applied to I from the last reflector
  Q.setIdentity(nf, nf);
  for (int j = rows - 1; j >= 0; --j) {
    if (beta(j) == 0) continue;
    for (int c = j; c < nf; ++c) {
      double s = Q(j, c);
      for (int i = j + 1; i < nf; ++i) s += M(i, j) * Q(i, c);
      s *= beta(j);
      Q(j, c) -= s;
      for (int i = j + 1; i < nf; ++i) Q(i, c) -= s * M(i, j);
    }
  }
  y.noalias() = R_inv.transpose().lazyProduct(b);
  x->noalias() = Q.leftCols(rows).lazyProduct(y);
  *N = Q.rightCols(nf - rows);
  return true;
}

}  // namespace

double RnsPlanner::Weight(double t) const {
  const double T = setup_.path->duration();
  const double start = (1 - settings_.rest_fraction) * T;
  double ramp = 1;
  if (t < start) {
    ramp = 0;
  } else if (t < T && settings_.rest_fraction > 0) {
    double x = (t - start) / (T - start);
    ramp = x * x * (3 - 2 * x);  // smooth step
  }
  return settings_.damping * (1 + settings_.rest_boost * ramp);
}

double RnsPlanner::Gain(double t) const {
  // in the rest phase, at least the rate that stops the self-motion by the end of the maneuver
  const double T = setup_.path->duration();
  if (t < (1 - settings_.rest_fraction) * T) return settings_.gain;
  double to_go = std::max(T - t, 0.0);
  return std::min(std::max(settings_.gain, settings_.rest_rate / (to_go + setup_.sim_dt)),
                  0.5 / setup_.sim_dt);
}

Eigen::VectorXd RnsPlanner::Law(const RolloutPoint& point) {
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  const int nf = static_cast<int>(free_.size());

  // path constraint A qdd = b on the free joints: A^+ and null-space basis N from one SVD
  // (per-thread buffers for the tick's small matrices: no allocation but the result's)
  thread_local Eigen::MatrixXd A, N, BN, H;  // N: orthonormal null-space basis (nf x (nf - rank))
  thread_local Eigen::VectorXd b, qdd_f, qd_f, zn, g, z;  // qdd_f: minimum-norm A^+ b
  thread_local Eigen::Matrix<double, 6, Eigen::Dynamic> B;
  thread_local Eigen::LDLT<Eigen::MatrixXd> ldlt;
  CopyColumns(point.task.A, free_, &A);
  b = point.xdd_cmd - point.task.h;
  // a diverged rollout (a warm start that ran away) stays non-finite: Eigen's SVD of non-finite
  // entries is undefined (it read out of bounds: global's warm start crashed on ssrms_5000kg)
  if (!A.allFinite() || !b.allFinite() || !point.qd_a.allFinite()) {
    predicted_cost_ = std::numeric_limits<double>::quiet_NaN();
    return Eigen::VectorXd::Constant(arm.n(), std::numeric_limits<double>::quiet_NaN());
  }
  if (exact_svd_ || !FullRankSplit(A, b, &qdd_f, &N)) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd.setThreshold(1e-10);
    const int rank = static_cast<int>(svd.rank());
    qdd_f = svd.solve(b);
    N = svd.matrixV().rightCols(nf - rank);
  }
  qd_f.resize(nf);
  for (int c = 0; c < nf; ++c) qd_f(c) = point.qd_a(free_[c]);

  // affine reaction model at this state, on the free columns
  // (the rollout's Evaluate just computed the drift, with its forces, on its scratch data:
  // after_drift; on a floating base w0 from them and the base's g, but with exact_svd, as
  // before, from a second recursion)
  thread_local ReactionModel rm;
  ComputeReactionModel(m, rollout_->scratch(), arm, point.coupling, true,
                       /*linear_floating_w0=*/!exact_svd_, &rm);
  CopyColumns(rm.B, free_, &B);
  Eigen::Matrix<double, 6, 1> wdiag;
  wdiag << Eigen::Vector3d::Constant(setup_.w_force), Eigen::Vector3d::Constant(setup_.w_moment);

  // least squares in the self-motion coordinates z (coefficient-wise products: the matrices are
  // at most 6 x 7, where Eigen's gemv/gemm kernels cost more than the arithmetic)
  zn.noalias() = N.transpose().lazyProduct(qd_f);
  self_motion_speed_ = zn.norm();
  if (N.cols() > 0) {
    const double lambda = Weight(point.t);
    BN.noalias() = B.lazyProduct(N);
    Eigen::Matrix<double, 6, 1> r0 = B.lazyProduct(qdd_f) + rm.w0;
    H.noalias() = BN.transpose().lazyProduct(wdiag.asDiagonal() * BN);
    H.diagonal().array() += lambda + 1e-12;
    g = BN.transpose().lazyProduct(wdiag.asDiagonal() * r0) + lambda * Gain(point.t) * zn;
    ldlt.compute(H);
    z = -ldlt.solve(g);
    qdd_f += N.lazyProduct(z);
  }
  Eigen::Matrix<double, 6, 1> w = B.lazyProduct(qdd_f) + rm.w0;
  predicted_cost_ = (wdiag.array() * w.array().square()).sum();

  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(arm.n());
  for (int c = 0; c < nf; ++c) qdd(free_[c]) = qdd_f(c);
  return qdd;
}

void RnsPlanner::Plan(const PlannerState& state, JointPlan* plan) {
  // one tick, from the measured state
  plan->Reset(state.time, setup_.sim_dt, setup_.arm->n());
  qpos_ = state.qpos;  // (the planner's buffers: no allocation per tick)
  qvel_ = state.qvel;
  // the law reads the drift's forces (ComputeReactionModel's after_drift) but where it reruns
  // the recursion (floating, exact_svd)
  rollout_->set_drift_forces(!setup_.arm->floating || !exact_svd_);
  rollout_->Run(
      state.time, 1, [this](const RolloutPoint& p) { return Law(p); }, &qpos_, &qvel_, plan);
}

std::vector<std::string> RnsPlanner::DiagnosticNames() const {
  return {"self_motion_speed", "rns_weight", "rns_predicted_cost"};
}

void RnsPlanner::Diagnostics(double t, std::vector<double>* values) const {
  *values = {self_motion_speed_, Weight(t), predicted_cost_};
}

std::vector<std::pair<std::string, std::string>> RnsPlanner::Info() const {
  return {{"damping", fmt::format("{}", settings_.damping)},
          {"gain", fmt::format("{}", settings_.gain)},
          {"rest_fraction", fmt::format("{}", settings_.rest_fraction)},
          {"rest_boost", fmt::format("{}", settings_.rest_boost)},
          {"rest_rate", fmt::format("{}", settings_.rest_rate)}};
}

}  // namespace basereact

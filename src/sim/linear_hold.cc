#include "sim/linear_hold.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <utility>

namespace basereact {
namespace {

// The forward differences' step: in rad, m, rad/s, m/s alike (the hold's deviations are of its
// order or smaller; the truncation error is O(h), the rounding O(1e-16 / h)).
constexpr double kStep = 1e-7;
// A decaying mode is settled when it is below this fraction of its start.
constexpr double kSettled = 1e-17;

bool AllFinite(const Eigen::MatrixXd& x) { return x.allFinite(); }

}  // namespace

std::optional<LinearHold> LinearHold::Build(const mjModel* m, const mjData* at,
                                            const HoldTickMap& map, mjData* scratch,
                                            std::string* reason) {
  LinearHold h;
  h.dt_ = m->opt.timestep;
  h.nv_ = m->nv;
  h.na_ = m->na;
  for (int j = 0; j < m->njnt; ++j) {
    const int adr = m->jnt_dofadr[j];
    const int n = m->jnt_type[j] == mjJNT_FREE ? 6 : m->jnt_type[j] == mjJNT_BALL ? 3 : 1;
    for (int i = 0; i < n; ++i) {
      (m->jnt_type[j] == mjJNT_FREE ? h.free_dofs_ : h.position_dofs_).push_back(adr + i);
    }
  }
  h.qpos_h_ = Eigen::Map<const Eigen::VectorXd>(at->qpos, m->nq);
  h.qvel_h_ = Eigen::Map<const Eigen::VectorXd>(at->qvel, m->nv);
  h.act_h_ = Eigen::Map<const Eigen::VectorXd>(at->act, m->na);
  const int nx = static_cast<int>(h.position_dofs_.size()) + m->nv + m->na;
  const double t = at->time;

  // 1. the exact tick from x_h (b) and the outputs at x_h (y_h)
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nx);
  auto tick = [&](const Eigen::VectorXd& from, Eigen::VectorXd* to) {
    h.Perturb(m, from, scratch);
    scratch->time = t;
    map.step(scratch);
    h.Difference(m, scratch, to);
  };
  auto output = [&](const Eigen::VectorXd& from, Eigen::VectorXd* out) {
    h.Perturb(m, from, scratch);
    scratch->time = t;
    map.forward(scratch);
    map.output(scratch, out->data());
  };
  tick(zero, &h.b_);
  h.y_h_.resize(map.outputs);
  output(zero, &h.y_h_);

  // 2. A and C by forward differences, one state direction at a time
  h.A_.resize(nx, nx);
  h.C_.resize(map.outputs, nx);
  Eigen::VectorXd plus(nx), y_plus(map.outputs);
  for (int j = 0; j < nx; ++j) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(nx);
    d(j) = kStep;
    tick(d, &plus);
    h.A_.col(j) = (plus - h.b_) / kStep;
    output(d, &y_plus);
    h.C_.col(j) = (y_plus - h.y_h_) / kStep;
  }
  if (!AllFinite(h.A_) || !AllFinite(h.C_) || !h.b_.allFinite() || !h.y_h_.allFinite()) {
    *reason = "the linearization is not finite";
    return std::nullopt;
  }

  h.e_ = zero;
  h.y_ = h.y_h_;
  h.free_displacement_ = Eigen::VectorXd::Zero(static_cast<int>(h.free_dofs_.size()));
  h.free_velocity_.resize(static_cast<int>(h.free_dofs_.size()));
  for (size_t i = 0; i < h.free_dofs_.size(); ++i) h.free_velocity_(i) = h.qvel_h_(h.free_dofs_[i]);
  return h;
}

bool LinearHold::FindModes(std::string* reason) {
  FindSettling();
  if (slowest_decay_ > 1 + kRigidTolerance) {
    *reason = fmt::format("a mode of the hold grows (|lambda| = {:.9g} per tick)", slowest_decay_);
    return false;
  }
  return true;
}

void LinearHold::FindSettling() {
  const Eigen::EigenSolver<Eigen::MatrixXd> modes(A_, /*computeEigenvectors=*/false);
  long settle = 1;
  bool never = false;
  slowest_decay_ = 0;
  for (int i = 0; i < modes.eigenvalues().size(); ++i) {
    const std::complex<double> lambda = modes.eigenvalues()(i);
    if (std::abs(lambda - 1.0) <= kRigidTolerance) continue;  // conserved
    const double r = std::abs(lambda);
    slowest_decay_ = std::max(slowest_decay_, r);
    if (r >= 1 - 1e-12) {
      never = true;  // undamped (or growing: Build refuses it)
      continue;
    }
    if (r > 0)
      settle = std::max(settle, static_cast<long>(std::ceil(std::log(kSettled) / std::log(r))));
  }
  settle_ticks_ = never ? -1 : settle;
}

void LinearHold::Perturb(const mjModel* m, const Eigen::VectorXd& e, mjData* d) const {
  const int np = static_cast<int>(position_dofs_.size());
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(nv_);
  for (int i = 0; i < np; ++i) dq(position_dofs_[i]) = e(i);
  if (free_displacement_.size()) {
    for (size_t i = 0; i < free_dofs_.size(); ++i) dq(free_dofs_[i]) = free_displacement_(i);
  }
  mju_copy(d->qpos, qpos_h_.data(), m->nq);
  mj_integratePos(m, d->qpos, dq.data(), 1);
  for (int i = 0; i < nv_; ++i) d->qvel[i] = qvel_h_(i) + e(np + i);
  for (int i = 0; i < na_; ++i) d->act[i] = act_h_(i) + e(np + nv_ + i);
}

void LinearHold::Difference(const mjModel* m, const mjData* d, Eigen::VectorXd* e) const {
  const int np = static_cast<int>(position_dofs_.size());
  Eigen::VectorXd dq(nv_);
  mj_differentiatePos(m, dq.data(), 1, qpos_h_.data(), d->qpos);
  e->resize(np + nv_ + na_);
  for (int i = 0; i < np; ++i) (*e)(i) = dq(position_dofs_[i]);
  for (int i = 0; i < nv_; ++i) (*e)(np + i) = d->qvel[i] - qvel_h_(i);
  for (int i = 0; i < na_; ++i) (*e)(np + nv_ + i) = d->act[i] - act_h_(i);
}

void LinearHold::Advance() {
  const int np = static_cast<int>(position_dofs_.size());
  if (settle_ticks_ >= 0 && k_ >= settle_ticks_) {
    if (de_.size() == 0) {  // the settled increment, once
      next_.noalias() = A_ * e_;
      next_ += b_;
      de_ = next_ - e_;
      dy_.noalias() = C_ * de_;
    }
    e_ += de_;
    y_ += dy_;
  } else {
    next_.noalias() = A_ * e_;
    next_ += b_;
    e_.swap(next_);
    y_.noalias() = C_ * e_;
    y_ += y_h_;
  }
  for (size_t i = 0; i < free_dofs_.size(); ++i) {
    const double v = qvel_h_(free_dofs_[i]) + e_(np + free_dofs_[i]);
    free_displacement_(i) += 0.5 * dt_ * (free_velocity_(i) + v);
    free_velocity_(i) = v;
  }
  ++k_;
}

void LinearHold::State(const mjModel* m, mjData* d) const { Perturb(m, e_, d); }

}  // namespace basereact

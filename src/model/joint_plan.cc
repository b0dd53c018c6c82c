#include "model/joint_plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace basereact {

void JointPlan::Reset(double t0, double dt, int n) {
  t0_ = t0;
  dt_ = dt;
  size_ = 0;
  if (q_.rows() != n) {
    q_.resize(n, 0);
    qd_.resize(n, 0);
    qdd_.resize(n, 0);
  }
}

void JointPlan::Append(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const Eigen::VectorXd& qdd) {
  if (size_ == q_.cols()) {
    int capacity = std::max<int>(16, 2 * size_);
    q_.conservativeResize(Eigen::NoChange, capacity);
    qd_.conservativeResize(Eigen::NoChange, capacity);
    qdd_.conservativeResize(Eigen::NoChange, capacity);
  }
  q_.col(size_) = q;
  qd_.col(size_) = qd;
  qdd_.col(size_) = qdd;
  ++size_;
}

void JointPlan::Evaluate(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd,
                         Eigen::VectorXd* qdd) const {
  if (size_ == 0) throw std::logic_error("JointPlan::Evaluate on an empty plan");
  // knot at or before t; a small tolerance keeps t_k itself on knot k despite rounding
  int k = static_cast<int>(std::floor((t - t0_) / dt_ + 1e-9));
  k = std::clamp(k, 0, size_ - 1);
  double tau = t - (t0_ + k * dt_);
  *q = q_.col(k) + tau * qd_.col(k) + 0.5 * tau * tau * qdd_.col(k);
  *qd = qd_.col(k) + tau * qdd_.col(k);
  *qdd = qdd_.col(k);
}

void JointPlan::BlendFrom(const JointPlan& previous, double duration) {
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k < size_; ++k) {
    const double s = k * dt_ / duration;
    if (s >= 1) break;
    const double s2 = s * s, s3 = s2 * s;
    const double w = 1 - (10 * s3 - 15 * s3 * s + 6 * s3 * s2);
    const double w1 = -(30 * s2 - 60 * s3 + 30 * s2 * s2) / duration;
    previous.Evaluate(t0_ + k * dt_, &q, &qd, &qdd);
    const Eigen::VectorXd dq = q - q_.col(k), dqd = qd - qd_.col(k), dqdd = qdd - qdd_.col(k);
    q_.col(k) += w * dq;
    qd_.col(k) += w * dqd + w1 * dq;
    qdd_.col(k) += w * dqdd;  // not the offset's own derivatives: see the declaration
  }
}

}  // namespace basereact

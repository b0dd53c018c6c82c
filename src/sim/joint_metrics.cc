#include "sim/joint_metrics.h"

#include <algorithm>

namespace basereact {

ReversalCounter::ReversalCounter(int n, double threshold)
    : threshold_(threshold), last_sign_(n, 0), counts_(n, 0) {}

void ReversalCounter::Add(const Eigen::VectorXd& rate) {
  for (int i = 0; i < static_cast<int>(counts_.size()); ++i) {
    const int sign = rate(i) > threshold_ ? 1 : rate(i) < -threshold_ ? -1 : 0;
    if (sign == 0) continue;
    if (last_sign_[i] == -sign) ++counts_[i];
    last_sign_[i] = sign;
  }
}

void TorqueStepMeter::Add(const Eigen::VectorXd& tau, double t, bool replan) {
  if (last_.size() == tau.size()) {
    const double step = (tau - last_).cwiseAbs().maxCoeff();
    if (step > max_step_) {
      max_step_ = step;
      max_step_t_ = t;
    }
    if (replan) max_replan_step_ = std::max(max_replan_step_, step);
  }
  last_ = tau;
}

}  // namespace basereact

#include "sim/joint_servo.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace basereact {
namespace {

// A first-order low-pass's update weight per tick for corner w (rad/s): 1 - exp(-w dt).
double Weight(double w, double dt) { return w > 0 ? 1 - std::exp(-w * dt) : 1.0; }

}  // namespace

TrackingGains ServoTrackingGains(const TrackingGains& gains, double tau_m, double dt) {
  const double bound = 1 / (4 * (tau_m + 1.5 * dt));
  const double natural = std::sqrt(gains.kp);
  if (!(natural > bound)) return gains;
  TrackingGains capped = gains;
  capped.kp = bound * bound;
  capped.kd = gains.kd * bound / natural;
  return capped;
}

ServoBandwidths DeriveServoBandwidths(const TrackingGains& gains, const ServoSettings& servo,
                                      double tau_m, double dt) {
  ServoBandwidths b;
  b.natural = std::sqrt(gains.kp);
  b.rate = servo.rate_cutoff_hz > 0 ? 2 * M_PI * servo.rate_cutoff_hz : 5 * b.natural;
  const double delay = tau_m + 1.5 * dt;
  b.observer = servo.observer_cutoff_hz > 0 ? 2 * M_PI * servo.observer_cutoff_hz
                                            : std::min(2 * b.natural, 1 / (4 * delay));
  return b;
}

JointServo::JointServo(const mjModel* nominal, const ArmIndex& nominal_arm,
                       std::vector<NominalJoint> joints, const ServoSettings& settings,
                       const ServoBandwidths& bandwidths, double dt)
    : actuators_(nominal_arm.actuators),
      joints_(std::move(joints)),
      bandwidths_(bandwidths),
      v_s_(settings.stiction_speed_rad_s),
      ff_fraction_(settings.feedforward_fraction),
      alpha_rate_(Weight(bandwidths.rate, dt)),
      alpha_observer_(Weight(bandwidths.observer, dt)),
      dt_(dt) {
  const int n = nominal_arm.n();
  model_damping_.resize(n);
  for (int i = 0; i < n; ++i) model_damping_(i) = nominal->dof_damping[nominal_arm.dofs[i]];
  const double tau_m = joints_.empty() ? 0.0 : joints_[0].time_constant_s;
  alpha_motor_ = tau_m > 0 ? 1 - std::exp(-dt / tau_m) : 1.0;
  q_prev_ = v_ = v_prev_ = u_ = u_motor_ = u_filtered_ = a_dist_ = Eigen::VectorXd::Zero(n);
}

void JointServo::Estimate(const ArmIndex& truth_arm, const double* qpos, double* qvel) {
  const int n = static_cast<int>(actuators_.size());
  for (int i = 0; i < n; ++i) {
    const double q = qpos[truth_arm.qpos[i]];
    double& rate = qvel[truth_arm.dofs[i]];
    if (!started_) {  // the first tick: the rate sensor's reading starts the estimate
      q_prev_(i) = q;
      v_(i) = v_prev_(i) = rate;
      continue;
    }
    v_prev_(i) = v_(i);
    v_(i) += alpha_rate_ * ((q - q_prev_(i)) / dt_ - v_(i));
    q_prev_(i) = q;
    // the command's path through the nominal motor lag and the same rate filter
    u_motor_(i) += alpha_motor_ * (u_(i) - u_motor_(i));
    u_filtered_(i) += alpha_rate_ * (u_motor_(i) - u_filtered_(i));
    const double residual = (v_(i) - v_prev_(i)) / dt_ - u_filtered_(i);
    if (!saturated_) a_dist_(i) += alpha_observer_ * (residual - a_dist_(i));
    rate = v_(i);
  }
  started_ = true;
}

void JointServo::AddFeedForward(const Eigen::VectorXd& qd_ref, const Eigen::VectorXd& qdd_cmd,
                                double* ctrl) {
  const int n = static_cast<int>(actuators_.size());
  saturated_ = false;
  for (int i = 0; i < n; ++i) {
    const NominalJoint& j = joints_[i];
    double& torque = ctrl[actuators_[i]];
    torque += ff_fraction_ * j.friction * std::tanh(qd_ref(i) / v_s_) +
              (j.damping - model_damping_(i)) * qd_ref(i);
    if (j.limit > 0 && std::abs(torque) >= j.limit) {
      torque = std::clamp(torque, -j.limit, j.limit);
      saturated_ = true;
    }
    u_(i) = qdd_cmd(i);
  }
}

}  // namespace basereact

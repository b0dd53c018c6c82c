#include "sim/nav_filter.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "realism/random.h"

namespace basereact {
namespace {

// The steady-state gain of a random walk driven by rate noise sigma_rate (per tick dt) observed
// with noise sigma_pose: sqrt(Q / R) for Q << R; 1 (the measurement itself) without pose noise.
double Gain(double sigma_pose, double sigma_rate, double dt) {
  if (!(sigma_pose > 0)) return 1;
  return std::clamp(sigma_rate * dt / sigma_pose, 1e-9, 1.0);
}

// The steady-state error's sigma of that filter: sqrt(sigma_pose sigma_rate dt); -1 (start from
// the measurement) when the pose is not filtered.
double SteadyError(double sigma_pose, double sigma_rate, double dt) {
  if (!(sigma_pose > 0) || !(sigma_rate > 0)) return -1;
  return std::sqrt(sigma_pose * sigma_rate * dt);
}

}  // namespace

NavigationFilter::NavigationFilter(const ArmIndex& arm, const NavigationSettings& nav, double dt,
                                   std::uint64_t seed)
    : qpos_adr_(arm.free_qpos),
      dof_adr_(arm.free_dof),
      dt_(dt),
      k_p_(Gain(nav.position_noise_m, nav.velocity_noise_m_s, dt)),
      k_a_(Gain(nav.attitude_noise_rad, nav.rate_noise_rad_s, dt)),
      start_p_(SteadyError(nav.position_noise_m, nav.velocity_noise_m_s, dt)),
      start_a_(SteadyError(nav.attitude_noise_rad, nav.rate_noise_rad_s, dt)),
      seed_(seed) {}

void NavigationFilter::Update(const double* true_qpos, const Eigen::VectorXd& qvel,
                              Eigen::VectorXd* qpos) {
  double* p_meas = qpos->data() + qpos_adr_;
  double* quat_meas = p_meas + 3;
  const double* v = qvel.data() + dof_adr_;
  const double* w = v + 3;
  if (!started_) {
    Rng rng(seed_, "nav/filter");
    const double* p_true = true_qpos + qpos_adr_;
    for (int i = 0; i < 3; ++i) {
      p_[i] = start_p_ < 0 ? p_meas[i] : p_true[i] + start_p_ * rng.Normal();
    }
    if (start_a_ < 0) {
      mju_copy4(quat_, quat_meas);
    } else {
      mju_copy4(quat_, p_true + 3);
      double e[3];
      for (double& x : e) x = start_a_ * rng.Normal();
      mju_quatIntegrate(quat_, e, 1);
    }
    started_ = true;
  } else {
    double w_mean[3];
    for (int i = 0; i < 3; ++i) {
      p_[i] += 0.5 * dt_ * (v_prev_[i] + v[i]);
      w_mean[i] = 0.5 * (w_prev_[i] + w[i]);
    }
    mju_quatIntegrate(quat_, w_mean, dt_);
    for (int i = 0; i < 3; ++i) p_[i] += k_p_ * (p_meas[i] - p_[i]);
    double e[3];
    mju_subQuat(e, quat_meas, quat_);  // quat_ * exp(e) = quat_meas
    mju_quatIntegrate(quat_, e, k_a_);
  }
  mju_copy3(v_prev_, v);
  mju_copy3(w_prev_, w);
  mju_copy3(p_meas, p_);
  mju_copy4(quat_meas, quat_);
}

}  // namespace basereact

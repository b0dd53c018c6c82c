// The floating base's navigation filter (realism.nav.filter = "complementary", docs/realism.md):
// the navigation solution's pose, fused with its own velocity and rate, before the planners and
// the joint law see it. Per tick, for position p and attitude R (a quaternion):
//   predict   p += dt (v_k-1 + v_k) / 2,          R <- R exp(dt (w_k-1 + w_k) / 2)   (body rate)
//   correct   p += k_p (p_meas - p),              R <- R exp(k_a log(R^-1 R_meas))
// with the gains of the steady-state Kalman filter of a random walk driven by the rate noise and
// observed through the pose noise, k = sigma_rate dt / sigma_pose (k << 1; the filter's time
// constant sigma_pose / sigma_rate): the pose error falls from sigma_pose to about
// sqrt(sigma_pose sigma_rate dt) (flight: 5 mm -> 0.07 mm, 82 -> 2.9 urad). The base's
// velocity and rate are left as measured (their noise, measured, costs nothing: docs/realism.md).
#ifndef BASEREACT_SIM_NAV_FILTER_H_
#define BASEREACT_SIM_NAV_FILTER_H_

#include <Eigen/Core>
#include <cstdint>

#include "model/arm.h"
#include "realism/realism.h"

namespace basereact {

class NavigationFilter {
 public:
  // \param[in] arm  the floating base's index (its free joint's qpos and dofs)
  // \param[in] nav  the navigation noise (its sigmas give the gains; a zero pose sigma keeps that
  //                 pose as measured)
  // \param[in] dt   the control tick (s)
  // \param[in] seed the run's seed (the start's draw)
  NavigationFilter(const ArmIndex& arm, const NavigationSettings& nav, double dt,
                   std::uint64_t seed);

  // Replaces the free joint's position and attitude in `qpos` (the truth's layout) with the
  // filter's estimate, given this tick's measurement in qpos and qvel. The first call starts the
  // filter where a filter running before the maneuver would be: the true pose (`true_qpos`, the
  // truth's qpos) plus a draw of its steady-state error, sqrt(sigma_pose sigma_rate dt) per axis
  // (stream "nav/filter" of `seed`); without a rate noise, the measurement.
  void Update(const double* true_qpos, const Eigen::VectorXd& qvel, Eigen::VectorXd* qpos);

  double position_gain() const { return k_p_; }
  double attitude_gain() const { return k_a_; }

 private:
  int qpos_adr_, dof_adr_;
  double dt_, k_p_, k_a_;
  double start_p_, start_a_;  // the steady-state error's sigmas (m, rad)
  std::uint64_t seed_;
  bool started_ = false;
  double p_[3] = {0, 0, 0}, quat_[4] = {1, 0, 0, 0};
  double v_prev_[3] = {0, 0, 0}, w_prev_[3] = {0, 0, 0};
};

}  // namespace basereact

#endif  // BASEREACT_SIM_NAV_FILTER_H_

/// \file
/// A planned arm-joint reference: knots every `dt` with constant acceleration in between, so
///   q(t_k + tau) = q_k + tau qd_k + tau^2 / 2 qdd_k,  qd(t_k + tau) = qd_k + tau qdd_k,
/// exact for the kinematic rollouts the planners integrate. Units: rad, rad/s, rad/s^2.
#ifndef BASEREACT_MODEL_JOINT_PLAN_H_
#define BASEREACT_MODEL_JOINT_PLAN_H_

#include <Eigen/Core>

namespace basereact {

/// An arm-joint reference: knots (q, qd, qdd) of n joints spaced dt from start_time, the
/// acceleration constant over each knot's interval (rad, rad/s, rad/s^2).
class JointPlan {
 public:
  /// Empties the plan: knots will start at t0, spaced dt, for n joints.
  /// \param[in] t0  the first knot's time (s)
  /// \param[in] dt  the knots' spacing (s)
  /// \param[in] n  the number of joints
  void Reset(double t0, double dt, int n);

  /// Appends the knot at t0 + size() * dt.
  /// \param[in] q  joint positions (dim n, rad)
  /// \param[in] qd  joint velocities (dim n, rad/s)
  /// \param[in] qdd  joint accelerations over the knot's interval (dim n, rad/s^2)
  void Append(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd);

  /// \return the number of knots
  int size() const { return size_; }  ///< number of knots
  /// \return the number of joints n
  int joints() const { return static_cast<int>(q_.rows()); }  ///< n
  /// \return t0 (s)
  double start_time() const { return t0_; }  ///< the first knot's time (s)
  /// The plan covers [start_time, end_time): its last knot's interval ends there.
  /// \return start_time() + size() dt (s)
  double end_time() const { return t0_ + size_ * dt_; }
  /// \return the knots' spacing dt (s)
  double dt() const { return dt_; }

  /// Reference at time t from the knot at or before t (the first or last knot outside the range).
  /// \param[in] t  time (s)
  /// \param[out] q  joint positions (dim n, rad)
  /// \param[out] qd  joint velocities (dim n, rad/s)
  /// \param[out] qdd  joint accelerations (dim n, rad/s^2)
  void Evaluate(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) const;
  /// Blends this plan (just made) in from `previous` (the plan it replaces) over its first
  /// `duration` seconds, with the quintic w(s) = 1 - (10 s^3 - 15 s^4 + 6 s^5), s = (t -
  /// start_time) / duration, and p the previous plan at t (extrapolated past its end at its last
  /// knot's acceleration): position q = q_new + w (p - q_new), rate its derivative, acceleration
  /// qdd_new + w (pdd - qdd_new). At the start the reference's position, rate and acceleration
  /// are the previous plan's (no step in the tracking law's torque), after `duration` this
  /// plan's as made; knots from `duration` on are left as they are. The acceleration leaves out
  /// the offset's own derivatives on purpose: the offset is the tracking error the new plan
  /// starts from (it starts at the sensed state), which the feedback closes as w falls; fed
  /// forward, its second derivative (up to 5.8 |p - q_new| / duration^2) would drive the arm
  /// away from where it is and back (measured: flight, example 3, `global`, a 20-ms blend with
  /// it: int G 195 against 29 without any blend).
  /// \param[in] previous  the plan replaced (n joints, not empty)
  /// \param[in] duration  the blend's length (s, > 0)
  void BlendFrom(const JointPlan& previous, double duration);

 private:
  double t0_ = 0, dt_ = 0;
  int size_ = 0;
  Eigen::MatrixXd q_, qd_, qdd_;  ///< n x capacity
};

}  // namespace basereact

#endif  // BASEREACT_MODEL_JOINT_PLAN_H_

/// \file
/// End-effector reference trajectory: the paper's curtate-cycloid straight line (eqs. 22-25).
///
/// A maneuver moves the end-effector from pose (p0, R0) to (p1, R1) along the straight line
/// p(t) = p0 + s(t) (p1 - p0) while rotating about the fixed world axis K of R1 R0^T:
/// R(t) = exp(s(t) Theta [K]x) R0, Theta K = log(R1 R0^T). Both motions share one normalized
/// profile s(t) in [0, 1] (the paper's "synchronized" y(t) and theta(t)), given parametrically by
///
///   t(rho)     = k (rho - c sin rho),                     0 <= rho <= 2 pi,  0 <= c < 1
///   ds/dt(rho) = (1 - cos rho) / (k pi (2 + c))           (eq. 24 with b1 = D / (k pi (2 + c)))
///   s''(rho)   = sin rho / (k^2 pi (2 + c) (1 - c cos rho))
///   s'''(rho)  = (cos rho - c) / (k^3 pi (2 + c) (1 - c cos rho)^3)
///
/// so the total time is T = 2 pi k, the peak acceleration occurs at rho = acos(c) with
/// s''_max = 1 / (k^2 pi (2 + c) sqrt(1 - c^2)), and the peak jerk at rho = 0 and 2 pi with
/// |s'''| = 1 / (k^3 pi (2 + c) (1 - c)^2). All quantities in SI units (s, m, rad).
#ifndef BASEREACT_MODEL_TRAJECTORY_H_
#define BASEREACT_MODEL_TRAJECTORY_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace basereact {

/// c that maximizes (2 + c) sqrt(1 - c^2), i.e. gives the minimum-time cycloid for a given peak
/// acceleration: c* = (sqrt(3) - 1) / 2.
inline constexpr double kMinTimeCycloidC = 0.36602540378443865;

/// Normalized curtate-cycloid profile s(t): s(0) = 0, s(T) = 1, zero velocity at both ends.
class CycloidProfile {
 public:
  /// Profile with total time `duration` (s) and shape parameter `c` in [0, 1).
  /// \param[in] duration  total time T (s), > 0
  /// \param[in] c  shape parameter, in [0, 1)
  CycloidProfile(double duration, double c);

  /// Minimum-time profile whose peak normalized acceleration is `peak_accel` (1/s^2).
  /// \param[in] peak_accel  peak |s''| (1/s^2), > 0
  /// \return the profile with c = kMinTimeCycloidC
  static CycloidProfile MinimumTime(double peak_accel);

  /// Profile of total time `duration` whose peak normalized acceleration equals `peak_accel`
  /// exactly. Of the two c that do so when both exist, takes the smaller (lower jerk). Throws
  /// std::invalid_argument when no c in [0, 1) reaches it (duration too short for the limit).
  /// \param[in] duration  total time T (s), > 0
  /// \param[in] peak_accel  peak |s''| (1/s^2), > 0
  /// \return the profile
  static CycloidProfile WithDuration(double duration, double peak_accel);

  /// \return T (s)
  double duration() const { return duration_; }  ///< total time T (s)
  /// \return c, in [0, 1)
  double c() const { return c_; }  ///< shape parameter in [0, 1)
  /// \return k (s)
  double k() const { return k_; }  ///< time scale T / (2 pi) (s)

  /// Cycloid parameter rho(t) in [0, 2 pi]; solves Kepler's equation t = k (rho - c sin rho).
  /// t is clamped to [0, T].
  /// \param[in] t  time (s)
  /// \return rho (rad), in [0, 2 pi]
  double Rho(double t) const;

  /// s, ds/dt, d2s/dt2, d3s/dt3 at time t; constant (1, 0, 0, 0) after T and (0, 0, 0, 0) before 0.
  struct Sample {
    double s;     ///< s (1)
    double sd;    ///< ds/dt (1/s)
    double sdd;   ///< d2s/dt2 (1/s^2)
    double sddd;  ///< d3s/dt3 (1/s^3)
  };
  /// The sample at time t (s).
  /// \param[in] t  time (s)
  /// \return s (1), ds/dt (1/s), d2s/dt2 (1/s^2), d3s/dt3 (1/s^3)
  Sample Evaluate(double t) const;

  /// Closed forms: peak |s''| (at rho = acos c) and peak |s'''| (at rho = 0, 2 pi).
  /// \return peak |s''| (1/s^2)
  double PeakAccel() const;
  /// Peak |s'''| (1/s^3), at rho = 0, 2 pi.
  /// \return peak |s'''| (1/s^3)
  double PeakJerk() const;

 private:
  double duration_, c_, k_;
};

/// Desired end-effector pose and its derivatives at one instant, world frame.
struct PoseSample {
  Eigen::Vector3d p;          ///< position (m)
  Eigen::Vector3d v;          ///< velocity (m/s)
  Eigen::Vector3d a;          ///< acceleration (m/s^2)
  Eigen::Vector3d j;          ///< jerk (m/s^3)
  Eigen::Matrix3d R;          ///< orientation (world from end-effector)
  Eigen::Vector3d w;          ///< angular velocity (rad/s)
  Eigen::Vector3d alpha;      ///< angular acceleration (rad/s^2)
  Eigen::Vector3d alpha_dot;  ///< its derivative (rad/s^3)
};

/// Straight-line, fixed-axis maneuver between two poses on a shared cycloid profile.
class CartesianPath {
 public:
  /// What sets the profile (see the constructor).
  struct Limits {
    double linear_accel = 0;   ///< peak |p''| allowed (m/s^2); > 0 when the path translates
    double angular_accel = 0;  ///< peak |w'| allowed (rad/s^2); 0 = no angular limit
    double duration = 0;       ///< total time (s); 0 = the minimum time the limits allow
    /// Time-scaled: the minimum-time shape (c = kMinTimeCycloidC) stretched or compressed to
    /// `duration` (required), the acceleration limits not applied: every duration gives the same
    /// path, uniformly faster or slower (the peak acceleration scales as 1 / duration^2).
    bool time_scaled = false;
  };

  /// The binding limit sets the profile: the normalized peak is min(linear_accel / D,
  /// angular_accel / Theta) over the limits that apply (D = |p1 - p0|, Theta the rotation
  /// angle). With a duration the binding limit is met exactly (CycloidProfile::WithDuration);
  /// without, the minimum-time profile; time_scaled: the minimum-time shape over the duration.
  /// Throws std::invalid_argument on inconsistent input (no motion and no duration, non-positive
  /// limits, duration too short, time_scaled without a duration).
  /// \param[in] p0  start position of the end-effector (m, world frame)
  /// \param[in] R0  start orientation (world from end-effector)
  /// \param[in] p1  end position (m, world frame)
  /// \param[in] R1  end orientation (world from end-effector)
  /// \param[in] limits  the acceleration limits, duration and time scaling that set the profile
  CartesianPath(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0, const Eigen::Vector3d& p1,
                const Eigen::Matrix3d& R1, const Limits& limits);

  /// The desired pose at time t (s), world frame; held at the ends outside [0, duration].
  /// \param[in] t  time (s), from the maneuver's start
  /// \return position, velocity, acceleration, jerk (m, m/s, m/s^2, m/s^3), orientation (world
  ///         from end-effector), angular velocity, acceleration and its derivative (rad/s, rad/s^2,
  ///         rad/s^3), world frame
  PoseSample Evaluate(double t) const;

  /// \return T (s)
  double duration() const { return profile_.duration(); }  ///< total time (s)
  /// \return the profile (valid for the path's lifetime)
  const CycloidProfile& profile() const { return profile_; }  ///< the shared profile s(t)
  /// \return D = |p1 - p0| (m)
  double distance() const { return distance_; }  ///< D (m)
  /// \return Theta, the rotation angle of R1 R0^T (rad), in [0, pi]
  double angle() const { return angle_; }  ///< Theta (rad)
  /// \return u = (p1 - p0) / D, world frame (zero when D = 0)
  const Eigen::Vector3d& direction() const { return u_; }  ///< unit u (zero when D = 0)
  /// \return K, world frame (zero when Theta = 0)
  const Eigen::Vector3d& axis() const { return axis_; }  ///< unit K (zero when Theta = 0)
  /// Peak |p''| (m/s^2).
  /// \return D PeakAccel() (m/s^2)
  double PeakLinearAccel() const { return distance_ * profile_.PeakAccel(); }
  /// Peak |w'| (rad/s^2).
  /// \return Theta PeakAccel() (rad/s^2)
  double PeakAngularAccel() const { return angle_ * profile_.PeakAccel(); }
  /// \return p0 (m, world frame)
  const Eigen::Vector3d& p0() const { return p0_; }  ///< start position (m, world)
  /// \return p1 (m, world frame)
  const Eigen::Vector3d& p1() const { return p1_; }  ///< end position (m, world)
  /// \return R0 (world from end-effector)
  const Eigen::Matrix3d& R0() const { return R0_; }  ///< start orientation (world from ee)
  /// \return R1 (world from end-effector)
  const Eigen::Matrix3d& R1() const { return R1_; }  ///< end orientation (world from ee)

 private:
  Eigen::Vector3d p0_, p1_, u_, axis_;
  Eigen::Matrix3d R0_, R1_;
  double distance_ = 0, angle_ = 0;
  CycloidProfile profile_;
};

}  // namespace basereact

#endif  // BASEREACT_MODEL_TRAJECTORY_H_

#include "model/trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/rotation.h"

namespace basereact {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;
constexpr double kTiny = 1e-12;  // distances / angles below this carry no acceleration limit

// Peak-acceleration shape factor: s''_max = 4 pi / (T^2 f(c)), f(c) = (2 + c) sqrt(1 - c^2).
double ShapeFactor(double c) { return (2 + c) * std::sqrt(1 - c * c); }

// Bisection for f(c) = target on [lo, hi], where f is monotone and brackets target. Returns the
// endpoint with f >= target, so the resulting peak acceleration never exceeds the limit.
double SolveShapeFactor(double lo, double hi, double target) {
  bool increasing = ShapeFactor(hi) > ShapeFactor(lo);
  for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
    double mid = 0.5 * (lo + hi);
    if ((ShapeFactor(mid) >= target) == increasing) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return increasing ? hi : lo;
}

// True when x is finite and > 0 (false for NaN).
bool IsPositive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

//---------------------------------- CycloidProfile ------------------------------------------------

// validate and store; k = T / (2 pi)
CycloidProfile::CycloidProfile(double duration, double c)
    : duration_(duration), c_(c), k_(duration / kTwoPi) {
  if (!IsPositive(duration)) {
    throw std::invalid_argument("CycloidProfile: duration must be positive and finite, got " +
                                std::to_string(duration));
  }
  if (!(c >= 0 && c < 1)) {
    throw std::invalid_argument("CycloidProfile: c must be in [0, 1), got " + std::to_string(c));
  }
}

// c = c*, and T from s''_max = 4 pi / (T^2 f(c*))
CycloidProfile CycloidProfile::MinimumTime(double peak_accel) {
  if (!IsPositive(peak_accel)) {
    throw std::invalid_argument("CycloidProfile::MinimumTime: peak_accel must be positive, got " +
                                std::to_string(peak_accel));
  }
  double duration = std::sqrt(4 * kPi / (peak_accel * ShapeFactor(kMinTimeCycloidC)));
  return CycloidProfile(duration, kMinTimeCycloidC);
}

// solve f(c) = 4 pi / (T^2 peak): lower branch [0, c*] when f >= f(0) = 2, else upper (c*, 1)
CycloidProfile CycloidProfile::WithDuration(double duration, double peak_accel) {
  if (!IsPositive(duration) || !IsPositive(peak_accel)) {
    throw std::invalid_argument(
        "CycloidProfile::WithDuration: duration and peak_accel must be positive, got " +
        std::to_string(duration) + " and " + std::to_string(peak_accel));
  }
  double target = 4 * kPi / (duration * duration * peak_accel);
  double f_max = ShapeFactor(kMinTimeCycloidC);
  if (target > f_max * (1 + 1e-12)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "CycloidProfile::WithDuration: duration " << duration
        << " s is too short for the acceleration limit " << peak_accel
        << " 1/s^2; the minimum duration is " << std::sqrt(4 * kPi / (peak_accel * f_max)) << " s";
    throw std::invalid_argument(msg.str());
  }
  double c;
  if (target >= f_max) {
    c = kMinTimeCycloidC;
  } else if (target >= ShapeFactor(0)) {
    c = SolveShapeFactor(0, kMinTimeCycloidC, target);
  } else {
    c = SolveShapeFactor(kMinTimeCycloidC, 1, target);
  }
  return CycloidProfile(duration, c);
}

// safeguarded Newton on g(rho) = rho - c sin rho - t/k, g' = 1 - c cos rho >= 1 - c > 0: keep a
// bracket [lo, hi] of the root and bisect when Newton leaves it or fails to halve the step
double CycloidProfile::Rho(double t) const {
  if (!(t > 0)) return 0;
  if (t >= duration_) return kTwoPi;
  double m = t / k_;
  double lo = 0, hi = kTwoPi, step_old = hi - lo;
  double rho = std::clamp(m + c_ * std::sin(m), lo, hi);
  for (int i = 0; i < 200; ++i) {
    double g = rho - c_ * std::sin(rho) - m;
    if (g == 0) break;
    (g < 0 ? lo : hi) = rho;
    double step = g / (1 - c_ * std::cos(rho));
    if (!(rho - step > lo && rho - step < hi) || 2 * std::abs(step) > step_old) {
      step = rho - 0.5 * (lo + hi);  // bisection
    }
    rho -= step;
    step_old = std::abs(step);
    if (step_old <= 1e-15 * (1 + rho)) break;
  }
  return std::clamp(rho, 0.0, kTwoPi);
}

// closed forms in rho; constant outside [0, T]
CycloidProfile::Sample CycloidProfile::Evaluate(double t) const {
  if (t < 0) return {0, 0, 0, 0};
  if (t > duration_) return {1, 0, 0, 0};
  double rho = Rho(t), c = c_, k = k_;
  double sin_rho = std::sin(rho), cos_rho = std::cos(rho);
  double denom = kPi * (2 + c);
  double q = 1 - c * cos_rho;  // dt/drho / k
  Sample out;
  out.s = (rho - (1 + c) * sin_rho + c * (rho / 2 + std::sin(2 * rho) / 4)) / denom;
  out.sd = (1 - cos_rho) / (k * denom);
  out.sdd = sin_rho / (k * k * denom * q);
  out.sddd = (cos_rho - c) / (k * k * k * denom * q * q * q);
  return out;
}

// 1 / (k^2 pi (2 + c) sqrt(1 - c^2))
double CycloidProfile::PeakAccel() const {
  return 1 / (k_ * k_ * kPi * (2 + c_) * std::sqrt(1 - c_ * c_));
}

// 1 / (k^3 pi (2 + c) (1 - c)^2)
double CycloidProfile::PeakJerk() const {
  return 1 / (k_ * k_ * k_ * kPi * (2 + c_) * (1 - c_) * (1 - c_));
}

//---------------------------------- CartesianPath -------------------------------------------------

namespace {

// Profile for a path of length D and angle Theta: the binding normalized limit, met exactly
// with a duration or at minimum time without; a fixed-duration min-time-shape cycloid when no
// limit applies.
CycloidProfile PathProfile(double distance, double angle, const CartesianPath::Limits& limits) {
  if (!(limits.linear_accel >= 0) || !(limits.angular_accel >= 0) || !(limits.duration >= 0) ||
      !std::isfinite(limits.linear_accel) || !std::isfinite(limits.angular_accel) ||
      !std::isfinite(limits.duration)) {
    throw std::invalid_argument(
        "CartesianPath: limits must be finite and non-negative (linear_accel " +
        std::to_string(limits.linear_accel) + ", angular_accel " +
        std::to_string(limits.angular_accel) + ", duration " + std::to_string(limits.duration) +
        ")");
  }
  if (limits.time_scaled) {
    if (!(limits.duration > 0)) {
      throw std::invalid_argument("CartesianPath: a time-scaled profile needs a duration > 0");
    }
    return CycloidProfile(limits.duration, kMinTimeCycloidC);
  }
  double peak = HUGE_VAL;  // normalized peak s''
  if (distance > kTiny) {
    if (limits.linear_accel <= 0) {
      throw std::invalid_argument("CartesianPath: the path translates " + std::to_string(distance) +
                                  " m but linear_accel is not > 0");
    }
    peak = limits.linear_accel / distance;
  }
  if (angle > kTiny && limits.angular_accel > 0) {
    peak = std::min(peak, limits.angular_accel / angle);
  }
  if (std::isinf(peak)) {
    if (limits.duration <= 0) {
      throw std::invalid_argument(
          "CartesianPath: no acceleration limit applies (no translation, and no rotation or no "
          "angular_accel), so a duration > 0 is required");
    }
    return CycloidProfile(limits.duration, kMinTimeCycloidC);
  }
  return limits.duration > 0 ? CycloidProfile::WithDuration(limits.duration, peak)
                             : CycloidProfile::MinimumTime(peak);
}

}  // namespace

// D, u from p1 - p0; Theta, K from log(R1 R0^T); profile from the binding limit
CartesianPath::CartesianPath(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0,
                             const Eigen::Vector3d& p1, const Eigen::Matrix3d& R1,
                             const Limits& limits)
    : p0_(p0),
      p1_(p1),
      u_(Eigen::Vector3d::Zero()),
      axis_(Eigen::Vector3d::Zero()),
      R0_(R0),
      R1_(R1),
      distance_((p1 - p0).norm()),
      angle_(LogSO3(R1 * R0.transpose()).norm()),
      profile_(PathProfile(distance_, angle_, limits)) {
  if (distance_ > 0) u_ = (p1 - p0) / distance_;
  if (angle_ > 0) axis_ = LogSO3(R1 * R0.transpose()) / angle_;
}

// p = p0 + s D u, R = exp(s Theta K) R0, derivatives scale sd, sdd, sddd
PoseSample CartesianPath::Evaluate(double t) const {
  CycloidProfile::Sample s = profile_.Evaluate(t);
  Eigen::Vector3d line = distance_ * u_, turn = angle_ * axis_;
  PoseSample out;
  out.p = p0_ + s.s * line;
  out.v = s.sd * line;
  out.a = s.sdd * line;
  out.j = s.sddd * line;
  out.R = ExpSO3(s.s * turn) * R0_;
  out.w = s.sd * turn;
  out.alpha = s.sdd * turn;
  out.alpha_dot = s.sddd * turn;
  return out;
}

}  // namespace basereact

// Tests for the curtate-cycloid profile and the straight-line, fixed-axis Cartesian path.
#include "model/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/rotation.h"

namespace basereact {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::vector<double> kShapes = {0.0, 0.2, kMinTimeCycloidC, 0.7, 0.9};

// f(c) = (2 + c) sqrt(1 - c^2), computed independently of the library.
double ShapeFactor(double c) { return (2 + c) * std::sqrt(1 - c * c); }

// Time of cycloid parameter rho for profile `p`, from the definition t = k (rho - c sin rho).
double TimeOfRho(const CycloidProfile& p, double rho) {
  double k = p.duration() / (2 * kPi);
  return k * (rho - p.c() * std::sin(rho));
}

// Angle of a rotation matrix from its trace (independent of LogSO3).
double AngleFromTrace(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0));
}

// Example 6 of the paper: start/end positions and roll-pitch-yaw orientations.
struct Example6 {
  Eigen::Vector3d p0{0.20, -0.5, 0.2}, p1{0.38, 0.62, 0.68};
  Eigen::Matrix3d R0 = RpyToMatrix({-0.47, 0.50, 0.73});
  Eigen::Matrix3d R1 = RpyToMatrix({1.0, 0.0, 0.0});
};

//---------------------------------- CycloidProfile ------------------------------------------------

TEST(CycloidProfileTest, EndpointsAndOutsideValues) {
  for (double c : kShapes) {
    CycloidProfile p(1.7, c);
    CycloidProfile::Sample start = p.Evaluate(0), end = p.Evaluate(p.duration());
    EXPECT_NEAR(start.s, 0, 1e-15) << "c=" << c;
    EXPECT_NEAR(end.s, 1, 1e-14) << "c=" << c;
    EXPECT_NEAR(start.sd, 0, 1e-15) << "c=" << c;
    EXPECT_NEAR(end.sd, 0, 1e-14) << "c=" << c;
    EXPECT_NEAR(start.sdd, 0, 1e-14) << "c=" << c;
    EXPECT_NEAR(end.sdd, 0, 1e-12) << "c=" << c;
    // Strictly inside the interval the profile moves forward.
    CycloidProfile::Sample mid = p.Evaluate(0.5 * p.duration());
    EXPECT_GT(mid.s, 0);
    EXPECT_LT(mid.s, 1);
    EXPECT_GT(mid.sd, 0);

    CycloidProfile::Sample before = p.Evaluate(-0.1), after = p.Evaluate(p.duration() + 0.1);
    EXPECT_EQ(before.s, 0);
    EXPECT_EQ(before.sd, 0);
    EXPECT_EQ(before.sdd, 0);
    EXPECT_EQ(before.sddd, 0);
    EXPECT_EQ(after.s, 1);
    EXPECT_EQ(after.sd, 0);
    EXPECT_EQ(after.sdd, 0);
    EXPECT_EQ(after.sddd, 0);
  }
}

TEST(CycloidProfileTest, RhoInvertsKeplerEquation) {
  for (double c : {0.0, 0.2, kMinTimeCycloidC, 0.7, 0.9, 0.99}) {
    CycloidProfile p(2.3, c);
    for (int i = 0; i <= 1000; ++i) {
      double rho = 2 * kPi * i / 1000;
      EXPECT_NEAR(p.Rho(TimeOfRho(p, rho)), rho, 1e-12) << "c=" << c << " rho=" << rho;
    }
    // And solves t = k (rho - c sin rho) at every t of a dense grid.
    for (int i = 0; i <= 10000; ++i) {
      double t = p.duration() * i / 10000;
      EXPECT_NEAR(TimeOfRho(p, p.Rho(t)), t, 1e-14) << "c=" << c << " t=" << t;
    }
    // t is clamped to [0, T].
    EXPECT_EQ(p.Rho(-1.0), 0);
    EXPECT_NEAR(p.Rho(p.duration() + 1.0), 2 * kPi, 1e-15);
  }
}

TEST(CycloidProfileTest, PeakAccelAtAcosCAndIsGridMax) {
  for (double c : kShapes) {
    CycloidProfile p(1.3, c);
    double peak = p.PeakAccel();
    double k = p.duration() / (2 * kPi);
    EXPECT_NEAR(peak, 1 / (k * k * kPi * (2 + c) * std::sqrt(1 - c * c)), 1e-12 * peak);
    EXPECT_NEAR(p.Evaluate(TimeOfRho(p, std::acos(c))).sdd, peak, 1e-12 * peak) << "c=" << c;

    double grid_max = -HUGE_VAL, grid_min = HUGE_VAL;
    const int n = 200000;
    for (int i = 0; i <= n; ++i) {
      double sdd = p.Evaluate(p.duration() * i / n).sdd;
      grid_max = std::max(grid_max, sdd);
      grid_min = std::min(grid_min, sdd);
    }
    EXPECT_LE(grid_max, peak * (1 + 1e-9)) << "c=" << c;
    EXPECT_GE(grid_max, peak * (1 - 1e-6)) << "c=" << c;
    // Deceleration is bounded by the same peak (it is the mirror of the acceleration phase).
    EXPECT_GE(grid_min, -peak * (1 + 1e-9)) << "c=" << c;
  }
}

TEST(CycloidProfileTest, EndJerkMatchesClosedForm) {
  for (double c : kShapes) {
    CycloidProfile p(0.8, c);
    double k = p.duration() / (2 * kPi);
    double jerk0 = 1 / (k * k * k * kPi * (2 + c) * (1 - c) * (1 - c));
    double jerk2pi = (1 - c) / (k * k * k * kPi * (2 + c) * std::pow(1 - c, 3));
    EXPECT_GT(jerk0, 0);
    EXPECT_NEAR(p.Evaluate(0).sddd, jerk0, 1e-12 * jerk0) << "c=" << c;
    EXPECT_NEAR(p.Evaluate(p.duration()).sddd, jerk2pi, 1e-12 * jerk2pi) << "c=" << c;
    EXPECT_NEAR(p.PeakJerk(), jerk0, 1e-12 * jerk0) << "c=" << c;
  }
}

TEST(CycloidProfileTest, DerivativesMatchFiniteDifferences) {
  for (double c : kShapes) {
    CycloidProfile p(1.1, c);
    double h = 1e-6 * p.duration();
    double sd_scale = 2 / (p.k() * kPi * (2 + c));  // peak sd (at rho = pi)
    for (int i = 1; i < 40; ++i) {
      double t = p.duration() * i / 40;
      CycloidProfile::Sample minus = p.Evaluate(t - h), mid = p.Evaluate(t),
                             plus = p.Evaluate(t + h);
      EXPECT_NEAR((plus.s - minus.s) / (2 * h), mid.sd, 1e-6 * sd_scale) << "c=" << c << " t=" << t;
      EXPECT_NEAR((plus.sd - minus.sd) / (2 * h), mid.sdd, 1e-6 * p.PeakAccel())
          << "c=" << c << " t=" << t;
      EXPECT_NEAR((plus.sdd - minus.sdd) / (2 * h), mid.sddd, 1e-6 * p.PeakJerk())
          << "c=" << c << " t=" << t;
    }
  }
}

TEST(CycloidProfileTest, VelocityIntegratesToOne) {
  for (double c : kShapes) {
    CycloidProfile p(2.9, c);
    const int n = 20000;  // even, Simpson's rule
    double h = p.duration() / n, sum = 0;
    for (int i = 0; i <= n; ++i) {
      double weight = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += weight * p.Evaluate(i * h).sd;
    }
    EXPECT_NEAR(sum * h / 3, 1, 1e-10) << "c=" << c;
  }
}

TEST(CycloidProfileTest, MinimumTime) {
  // c* maximizes f.
  EXPECT_NEAR(kMinTimeCycloidC, (std::sqrt(3.0) - 1) / 2, 1e-16);
  EXPECT_LT(ShapeFactor(kMinTimeCycloidC - 1e-4), ShapeFactor(kMinTimeCycloidC));
  EXPECT_LT(ShapeFactor(kMinTimeCycloidC + 1e-4), ShapeFactor(kMinTimeCycloidC));
  EXPECT_NEAR(ShapeFactor(kMinTimeCycloidC), 2.2018, 1e-4);

  for (double peak : {0.3, 3.7, 120.0}) {
    CycloidProfile p = CycloidProfile::MinimumTime(peak);
    double expected = std::sqrt(4 * kPi / (peak * ShapeFactor(kMinTimeCycloidC)));
    EXPECT_NEAR(p.duration(), expected, 1e-12 * expected);
    EXPECT_EQ(p.c(), kMinTimeCycloidC);
    EXPECT_NEAR(p.PeakAccel(), peak, 1e-12 * peak);
    // Any other shape with the same peak takes longer.
    for (double c : {0.0, 0.3, 0.45, 0.9}) {
      EXPECT_GT(std::sqrt(4 * kPi / (peak * ShapeFactor(c))), p.duration()) << "c=" << c;
    }
  }
}

TEST(CycloidProfileTest, WithDurationUpperBranch) {
  // Example 6 translation: f = 4 pi / (T^2 a / D) < 2 -> only the root in (c*, 1).
  double distance = (Eigen::Vector3d(0.20, -0.5, 0.2) - Eigen::Vector3d(0.38, 0.62, 0.68)).norm();
  double peak = 2 / distance;
  ASSERT_LT(4 * kPi / (4 * peak), 2);
  CycloidProfile p = CycloidProfile::WithDuration(2, peak);
  EXPECT_EQ(p.duration(), 2);
  EXPECT_NEAR(p.PeakAccel(), peak, 1e-12 * peak);
  EXPECT_LE(p.PeakAccel(), peak * (1 + 1e-14));
  EXPECT_GT(p.c(), kMinTimeCycloidC);
  EXPECT_LT(p.c(), 1);
}

TEST(CycloidProfileTest, WithDurationTakesLowerJerkRoot) {
  // Pick T and peak so that f = 2.1 in (2, f(c*)): two roots, one each side of c*.
  const double duration = 1.5, target = 2.1;
  double peak = 4 * kPi / (duration * duration * target);
  CycloidProfile p = CycloidProfile::WithDuration(duration, peak);
  EXPECT_NEAR(p.PeakAccel(), peak, 1e-12 * peak);
  EXPECT_GT(p.c(), 0);
  EXPECT_LT(p.c(), kMinTimeCycloidC);

  // The other root, by bisection here, gives the same peak but a larger jerk.
  double lo = kMinTimeCycloidC, hi = 1;
  for (int i = 0; i < 200; ++i) {
    double mid = 0.5 * (lo + hi);
    (ShapeFactor(mid) > target ? lo : hi) = mid;
  }
  CycloidProfile other(duration, lo);
  EXPECT_NEAR(other.PeakAccel(), peak, 1e-9 * peak);
  EXPECT_LT(p.PeakJerk(), other.PeakJerk());

  // f exactly 2 -> c = 0.
  double peak2 = 4 * kPi / (duration * duration * 2);
  EXPECT_NEAR(CycloidProfile::WithDuration(duration, peak2).c(), 0, 1e-12);
}

TEST(CycloidProfileTest, WithDurationTooShortThrows) {
  const double peak = 5;
  double min_duration = CycloidProfile::MinimumTime(peak).duration();
  try {
    CycloidProfile::WithDuration(0.99 * min_duration, peak);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("too short"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(min_duration).substr(0, 6)), std::string::npos) << msg;
  }
  EXPECT_THROW(CycloidProfile::WithDuration(min_duration * (1 - 1e-6), peak),
               std::invalid_argument);
  // At (just above) the minimum the shape is the minimum-time one.
  CycloidProfile p = CycloidProfile::WithDuration(min_duration * (1 + 1e-15), peak);
  EXPECT_NEAR(p.c(), kMinTimeCycloidC, 1e-5);
  EXPECT_NEAR(p.PeakAccel(), peak, 1e-9 * peak);
}

TEST(CycloidProfileTest, InvalidInputsThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CycloidProfile(0, 0.5), std::invalid_argument);
  EXPECT_THROW(CycloidProfile(-1, 0.5), std::invalid_argument);
  EXPECT_THROW(CycloidProfile(nan, 0.5), std::invalid_argument);
  EXPECT_THROW(CycloidProfile(1, -0.1), std::invalid_argument);
  EXPECT_THROW(CycloidProfile(1, 1.0), std::invalid_argument);
  EXPECT_THROW(CycloidProfile(1, nan), std::invalid_argument);
  EXPECT_NO_THROW(CycloidProfile(1, 0.0));
  EXPECT_THROW(CycloidProfile::MinimumTime(0), std::invalid_argument);
  EXPECT_THROW(CycloidProfile::MinimumTime(-2), std::invalid_argument);
  EXPECT_THROW(CycloidProfile::WithDuration(0, 1), std::invalid_argument);
  EXPECT_THROW(CycloidProfile::WithDuration(1, 0), std::invalid_argument);
  EXPECT_THROW(CycloidProfile::WithDuration(1, nan), std::invalid_argument);
}

//---------------------------------- CartesianPath -------------------------------------------------

TEST(CartesianPathTest, Endpoints) {
  Example6 ex;
  CartesianPath path(ex.p0, ex.R0, ex.p1, ex.R1, {2, 3.351, 2});
  PoseSample start = path.Evaluate(0), end = path.Evaluate(path.duration());
  EXPECT_LT((start.p - ex.p0).norm(), 1e-12);
  EXPECT_LT((end.p - ex.p1).norm(), 1e-12);
  EXPECT_LT((start.R - ex.R0).norm(), 1e-12);
  EXPECT_LT((end.R - ex.R1).norm(), 1e-12);
  EXPECT_LT(start.v.norm(), 1e-12);
  EXPECT_LT(end.v.norm(), 1e-12);
  EXPECT_LT(start.w.norm(), 1e-12);
  EXPECT_LT(end.w.norm(), 1e-12);
  // After the end the pose holds at the goal.
  PoseSample after = path.Evaluate(path.duration() + 1);
  EXPECT_LT((after.p - ex.p1).norm(), 1e-12);
  EXPECT_LT((after.R - ex.R1).norm(), 1e-12);
  EXPECT_EQ(after.v.norm(), 0);
  EXPECT_EQ(after.w.norm(), 0);
}

TEST(CartesianPathTest, PaperExample1MinimumTime) {
  Eigen::Vector3d p0(2.5, 2.5, 0), p1(3, 3, 0);
  Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
  CartesianPath path(p0, eye, p1, eye, {7, 0, 0});
  double distance = std::sqrt(0.5);
  double expected = std::sqrt(4 * kPi / ((7 / distance) * ShapeFactor(kMinTimeCycloidC)));
  EXPECT_NEAR(path.distance(), distance, 1e-15);
  EXPECT_NEAR(path.duration(), expected, 1e-12);
  EXPECT_GT(path.duration(), 0.758);
  EXPECT_LT(path.duration(), 0.760);
  EXPECT_NEAR(path.PeakLinearAccel(), 7, 1e-12);
  EXPECT_EQ(path.angle(), 0);
  EXPECT_EQ(path.axis().norm(), 0);
}

TEST(CartesianPathTest, PaperExample6LinearLimitBinds) {
  Example6 ex;
  CartesianPath path(ex.p0, ex.R0, ex.p1, ex.R1, {2, 3.351, 2});
  EXPECT_NEAR(path.angle(), AngleFromTrace(ex.R1 * ex.R0.transpose()), 1e-12);
  EXPECT_NEAR(path.angle(), 1.8239, 5e-4);
  EXPECT_EQ(path.duration(), 2);
  EXPECT_NEAR(path.PeakLinearAccel(), 2, 1e-9);
  EXPECT_GT(path.profile().c(), kMinTimeCycloidC);
  EXPECT_LT(path.profile().c(), 1);
  EXPECT_NEAR(path.PeakAngularAccel(), 2.96, 0.01);
  EXPECT_LT(path.PeakAngularAccel(), 3.351);

  // The peak of |p''| and |w'| over a grid matches the reported peaks.
  double max_a = 0, max_alpha = 0;
  for (int i = 0; i <= 20000; ++i) {
    PoseSample x = path.Evaluate(path.duration() * i / 20000);
    max_a = std::max(max_a, x.a.norm());
    max_alpha = std::max(max_alpha, x.alpha.norm());
  }
  EXPECT_LE(max_a, 2 * (1 + 1e-9));
  EXPECT_GE(max_a, 2 * (1 - 1e-4));
  EXPECT_NEAR(max_alpha, path.PeakAngularAccel(), 1e-4 * path.PeakAngularAccel());
}

TEST(CartesianPathTest, AngularLimitBinds) {
  Example6 ex;
  // Duration given: the angular limit 1.0 is met exactly, the linear one is not exceeded.
  CartesianPath timed(ex.p0, ex.R0, ex.p1, ex.R1, {2, 1.0, 4});
  EXPECT_NEAR(timed.PeakAngularAccel(), 1.0, 1e-9);
  EXPECT_LT(timed.PeakLinearAccel(), 2);
  // Minimum time: same binding limit, and the result is the min-time shape.
  CartesianPath fast(ex.p0, ex.R0, ex.p1, ex.R1, {2, 1.0, 0});
  EXPECT_NEAR(fast.PeakAngularAccel(), 1.0, 1e-12);
  EXPECT_LT(fast.PeakLinearAccel(), 2);
  EXPECT_EQ(fast.profile().c(), kMinTimeCycloidC);
  // Without the angular limit the same maneuver is faster and limited by translation.
  CartesianPath linear_only(ex.p0, ex.R0, ex.p1, ex.R1, {2, 0, 0});
  EXPECT_NEAR(linear_only.PeakLinearAccel(), 2, 1e-12);
  EXPECT_LT(linear_only.duration(), fast.duration());
}

TEST(CartesianPathTest, RotationAboutFixedAxis) {
  Example6 ex;
  CartesianPath path(ex.p0, ex.R0, ex.p1, ex.R1, {2, 3.351, 2});
  Eigen::Vector3d axis = path.axis();
  EXPECT_NEAR(axis.norm(), 1, 1e-15);
  EXPECT_LT((path.direction() - (ex.p1 - ex.p0).normalized()).norm(), 1e-15);
  const double h = 1e-5;
  for (int i = 1; i < 50; ++i) {
    double t = path.duration() * i / 50;
    PoseSample x = path.Evaluate(t);
    double s = path.profile().Evaluate(t).s;
    // Orientation: R(t) R0^T is a rotation by s Theta about K.
    Eigen::Vector3d rotvec = LogSO3(x.R * ex.R0.transpose());
    EXPECT_LT((rotvec - s * path.angle() * axis).norm(), 1e-12) << "t=" << t;
    // Position on the line.
    EXPECT_LT((x.p - (ex.p0 + s * (ex.p1 - ex.p0))).norm(), 1e-12) << "t=" << t;
    // Angular velocity (world frame) vs a finite difference of R; linear velocity vs p.
    PoseSample minus = path.Evaluate(t - h), plus = path.Evaluate(t + h);
    Eigen::Vector3d w_fd = LogSO3(plus.R * minus.R.transpose()) / (2 * h);
    EXPECT_LT((w_fd - x.w).norm(), 1e-6 * (1 + x.w.norm())) << "t=" << t;
    EXPECT_LT(((plus.p - minus.p) / (2 * h) - x.v).norm(), 1e-6) << "t=" << t;
    EXPECT_LT(((plus.w - minus.w) / (2 * h) - x.alpha).norm(), 1e-5) << "t=" << t;
    EXPECT_LT(((plus.alpha - minus.alpha) / (2 * h) - x.alpha_dot).norm(),
              1e-5 * (1 + x.alpha_dot.norm()))
        << "t=" << t;
    EXPECT_LT(((plus.a - minus.a) / (2 * h) - x.j).norm(), 1e-5 * (1 + x.j.norm())) << "t=" << t;
  }
}

TEST(CartesianPathTest, PureRotation) {
  Example6 ex;
  // Angular limit binds on its own.
  CartesianPath limited(ex.p0, ex.R0, ex.p0, ex.R1, {0, 3.0, 0});
  EXPECT_EQ(limited.distance(), 0);
  EXPECT_EQ(limited.direction().norm(), 0);
  EXPECT_NEAR(limited.PeakAngularAccel(), 3.0, 1e-12);
  // No angular limit: the duration sets a min-time-shape profile.
  CartesianPath timed(ex.p0, ex.R0, ex.p0, ex.R1, {0, 0, 1.5});
  EXPECT_EQ(timed.duration(), 1.5);
  EXPECT_EQ(timed.profile().c(), kMinTimeCycloidC);
  EXPECT_LT((timed.Evaluate(1.5).R - ex.R1).norm(), 1e-12);
  EXPECT_LT((timed.Evaluate(0.7).p - ex.p0).norm(), 1e-15);
}

TEST(CartesianPathTest, InvalidInputsThrow) {
  Example6 ex;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using Limits = CartesianPath::Limits;
  auto make = [&](const Eigen::Vector3d& p1, const Eigen::Matrix3d& R1, const Limits& limits) {
    return CartesianPath(ex.p0, ex.R0, p1, R1, limits);
  };
  // Translation without a linear limit.
  EXPECT_THROW(make(ex.p1, ex.R1, {0, 3, 2}), std::invalid_argument);
  // Negative or non-finite limits.
  EXPECT_THROW(make(ex.p1, ex.R1, {-2, 3, 2}), std::invalid_argument);
  EXPECT_THROW(make(ex.p1, ex.R1, {2, -3, 2}), std::invalid_argument);
  EXPECT_THROW(make(ex.p1, ex.R1, {2, 3, -1}), std::invalid_argument);
  EXPECT_THROW(make(ex.p1, ex.R1, {nan, 3, 2}), std::invalid_argument);
  EXPECT_THROW(make(ex.p1, ex.R1, {2, 3, nan}), std::invalid_argument);
  // No motion and no duration; pure rotation with neither angular limit nor duration.
  EXPECT_THROW(make(ex.p0, ex.R0, {2, 3, 0}), std::invalid_argument);
  EXPECT_THROW(make(ex.p0, ex.R1, {2, 0, 0}), std::invalid_argument);
  // Duration too short for the binding limit.
  EXPECT_THROW(make(ex.p1, ex.R1, {2, 3.351, 0.5}), std::invalid_argument);
  // Sanity: the valid counterparts do not throw.
  EXPECT_NO_THROW(make(ex.p0, ex.R0, {0, 0, 1}));
  EXPECT_NO_THROW(make(ex.p1, ex.R1, {2, 3.351, 2}));
}

}  // namespace
}  // namespace basereact

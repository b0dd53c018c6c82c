// The ISS microgravity requirements (station/microgravity_limits.h): the vibratory limit at the
// band centres against a typed table, the transient check on pulses just under and just over the
// limits, the margin report, and the rigid-station estimate against hand-computed cases.
#include "station/microgravity_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "sys/errors.h"

namespace basereact {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The vibratory limit per band, typed (not computed by the code under test): band index n, its
// exact centre 10^(n/10) Hz to 5 digits and the limit in µg to 4 digits, from the requirement's
// statement (1.6 µg for 0.01-0.1 Hz, f x 16 µg for 0.1-100 Hz, 1600 µg for 100-300 Hz) evaluated
// by hand at each centre. PIMS's printed band table could not be consulted (docs/microgravity.md,
// "Unverified"); these rows are what it must match. Nominal labels in the comments.
struct LimitRow {
  int n;
  double center_hz;
  double limit_ug;
};
constexpr LimitRow kLimitTable[] = {
    {-20, 0.01, 1.6},     {-19, 0.012589, 1.6}, {-18, 0.015849, 1.6},  // 0.0125, 0.016
    {-17, 0.019953, 1.6}, {-16, 0.025119, 1.6}, {-15, 0.031623, 1.6},  // 0.02 .. 0.0315
    {-14, 0.039811, 1.6}, {-13, 0.050119, 1.6}, {-12, 0.063096, 1.6},  // 0.04 .. 0.063
    {-11, 0.079433, 1.6}, {-10, 0.1, 1.6},      {-9, 0.12589, 2.014},  // 0.08 .. 0.125
    {-8, 0.15849, 2.536}, {-7, 0.19953, 3.192}, {-6, 0.25119, 4.019},  // 0.16 .. 0.25
    {-5, 0.31623, 5.060}, {-4, 0.39811, 6.370}, {-3, 0.50119, 8.019},  // 0.315 .. 0.5
    {-2, 0.63096, 10.10}, {-1, 0.79433, 12.71}, {0, 1.0, 16.0},        // 0.63 .. 1
    {1, 1.2589, 20.14},   {2, 1.5849, 25.36},   {3, 1.9953, 31.92},    // 1.25 .. 2
    {4, 2.5119, 40.19},   {5, 3.1623, 50.60},   {6, 3.9811, 63.70},    // 2.5 .. 4
    {7, 5.0119, 80.19},   {8, 6.3096, 101.0},   {9, 7.9433, 127.1},    // 5 .. 8
    {10, 10.0, 160.0},    {11, 12.589, 201.4},  {12, 15.849, 253.6},   // 10 .. 16
    {13, 19.953, 319.2},  {14, 25.119, 401.9},  {15, 31.623, 506.0},   // 20 .. 31.5
    {16, 39.811, 637.0},  {17, 50.119, 801.9},  {18, 63.096, 1010},    // 40 .. 63
    {19, 79.433, 1271},   {20, 100.0, 1600},    {21, 125.89, 1600},    // 80 .. 125
    {22, 158.49, 1600},   {23, 199.53, 1600},   {24, 251.19, 1600},    // 160 .. 250
};

// Tolerance 5e-4 relative: the typed values' rounding to 4 (centres: 5) significant digits.
TEST(MicrogravityLimitsTest, LimitAtBandCentresEqualsTheTable) {
  const std::vector<ThirdOctaveBand> bands = VibratoryRequirementBands();
  ASSERT_EQ(bands.size(), std::size(kLimitTable));
  for (size_t i = 0; i < bands.size(); ++i) {
    const LimitRow& row = kLimitTable[i];
    EXPECT_EQ(bands[i].index, row.n);
    EXPECT_NEAR(bands[i].center, row.center_hz, 5e-5 * row.center_hz) << row.n;
    EXPECT_NEAR(BandLimitUg(bands[i]), row.limit_ug, 5e-4 * row.limit_ug) << row.n;
  }
}

TEST(MicrogravityLimitsTest, CurveIsContinuousAndDefinedOnItsRangeOnly) {
  EXPECT_DOUBLE_EQ(VibratoryLimitUg(0.01), 1.6);
  EXPECT_DOUBLE_EQ(VibratoryLimitUg(0.1), 1.6);
  EXPECT_NEAR(VibratoryLimitUg(0.1000001), 1.6, 1e-5);
  EXPECT_DOUBLE_EQ(VibratoryLimitUg(100), 1600);
  EXPECT_DOUBLE_EQ(VibratoryLimitUg(300), 1600);
  EXPECT_DOUBLE_EQ(VibratoryLimitUg(2), 32);  // between centres: the curve
  EXPECT_THROW(VibratoryLimitUg(0.009), InputError);
  EXPECT_THROW(VibratoryLimitUg(301), InputError);
  EXPECT_DOUBLE_EQ(kMicroG, 9.80665e-6);
  EXPECT_NEAR(MarginDb(10, 1), 20, 1e-12);
  EXPECT_EQ(MarginDb(10, 0), std::numeric_limits<double>::infinity());
}

// A half-sine pulse of `peak` µg lasting `width` s starting at `start` s on axis `axis` of an
// `n`-sample record at `dt` s.
Eigen::MatrixX3d HalfSinePulse(int n, double dt, int axis, double start, double width,
                               double peak) {
  Eigen::MatrixX3d a = Eigen::MatrixX3d::Zero(n, 3);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt - start;
    if (t >= 0 && t <= width) a(k, axis) = peak * std::sin(kPi * t / width);
  }
  return a;
}

// Peak: a 10-ms half-sine (integral 2 peak width / pi = 6.4 µg s, inside its own limit) of 999
// µg passes and of 1001 µg fails, on that axis only. The samples hit the crest exactly (t = 5 ms).
TEST(MicrogravityLimitsTest, TransientPeakJustUnderAndJustOver) {
  const double dt = 1e-3;
  const TransientMargins under = CheckTransient(HalfSinePulse(20000, dt, 1, 3, 0.01, 999), dt);
  EXPECT_TRUE(under.compliant);
  EXPECT_NEAR(under.peak_ug[1], 999, 1e-9);
  EXPECT_GT(under.peak_margin_db[1], 0);
  const TransientMargins over = CheckTransient(HalfSinePulse(20000, dt, 1, 3, 0.01, 1001), dt);
  EXPECT_FALSE(over.compliant);
  EXPECT_NEAR(over.peak_margin_db[1], 20 * std::log10(1000.0 / 1001), 1e-9);
  EXPECT_LT(over.worst_margin_db, 0);
  EXPECT_EQ(over.peak_ug[0], 0);
  EXPECT_LT(over.integral_ug_s[1], kTransientIntegralUgS);  // only the peak fails
}

// Integral: a 20-s plateau of 0.99 µg gives at most 9.9 µg s in any 10-s window (passes); 1.01
// µg gives 10.1 (fails). Rectangle rule on whole samples: exact to rounding (1e-9).
TEST(MicrogravityLimitsTest, TransientIntegralJustUnderAndJustOver) {
  const double dt = 1e-3;
  const int n = 40000;
  for (double level : {0.99, 1.01}) {
    Eigen::MatrixX3d a = Eigen::MatrixX3d::Zero(n, 3);
    a.block(10000, 2, 20000, 1).setConstant(-level);  // sign does not matter: |integral|
    const TransientMargins t = CheckTransient(a, dt);
    EXPECT_NEAR(t.integral_ug_s[2], 10 * level, 1e-9) << level;
    EXPECT_EQ(t.compliant, level < 1) << level;
    EXPECT_NEAR(t.integral_margin_db[2], 20 * std::log10(1 / level), 1e-9) << level;
  }
}

// The integral is signed (a velocity change): a +6 / -6 µg s pulse pair 1 s apart gives 6, not 12,
// in the windows that hold both; clipped windows at the record's ends count (the station is quiet
// outside it), and a record shorter than the window gives its whole integral.
TEST(MicrogravityLimitsTest, WindowIntegralIsSignedAndSeesTheEnds) {
  const double dt = 0.01;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3000);  // 30 s
  x.segment(1000, 100).setConstant(6);              // 1 s at 6: +6 µg s
  x.segment(1200, 100).setConstant(-6);             // -6 µg s, 1 s later
  EXPECT_NEAR(MaxWindowIntegral(x, dt, 10), 6, 1e-9);
  Eigen::VectorXd edge = Eigen::VectorXd::Zero(3000);
  edge.head(50).setConstant(4);  // 0.5 s at 4 at the start: 2 µg s
  edge.tail(50).setConstant(4);  // and at the end
  EXPECT_NEAR(MaxWindowIntegral(edge, dt, 10), 2, 1e-9);
  EXPECT_NEAR(MaxWindowIntegral(Eigen::VectorXd::Constant(300, 0.5), dt, 10), 1.5, 1e-9);
  EXPECT_THROW(MaxWindowIntegral(x, 0, 10), InputError);
}

// The report on a 100-s record (dt 10 ms): a whole-cycle 1 Hz sine on x at 0.99 and 1.01 times
// the 16 µg limit (RMS A / sqrt 2) gives margins of +0.087 and -0.086 dB in the 1 Hz band, the
// worst band; its transient stays far inside (peak 23 µg, window integral <= 2A/(2 pi) = 7.2).
TEST(MicrogravityLimitsTest, ReportFindsTheWorstBandAndCompliance) {
  const double dt = 0.01;
  const int n = 10000;
  for (double ratio : {0.99, 1.01}) {
    Eigen::MatrixX3d a = Eigen::MatrixX3d::Zero(n, 3);
    const double amplitude = ratio * 16 * std::sqrt(2.0);
    for (int k = 0; k < n; ++k) a(k, 0) = amplitude * std::sin(2 * kPi * k * dt);
    const MicrogravityReport r = CheckMicrogravity(a, dt);
    ASSERT_FALSE(r.bands.empty());
    EXPECT_EQ(r.bands.front().band.index, -13);  // first band 100 s resolves
    EXPECT_EQ(r.bands.back().band.index, 16);    // last below Nyquist (50 Hz)
    EXPECT_EQ(r.worst_band.index, 0) << ratio;
    EXPECT_NEAR(r.worst_band_margin_db, -20 * std::log10(ratio), 1e-6) << ratio;
    EXPECT_EQ(r.vibratory_compliant, ratio < 1) << ratio;
    EXPECT_TRUE(r.transient.compliant) << ratio;
    EXPECT_EQ(r.compliant, ratio < 1) << ratio;
  }
  EXPECT_THROW(CheckMicrogravity(Eigen::MatrixX3d::Zero(5000, 3), dt), InputError);  // 50 s
}

// Hand-computed: m = 4e5 kg, I = diag(1e8, 2e8, 4e8) kg m^2, F = (40, 0, 0) N, tau = (0, 0, 400)
// N m, r = (10, 0, 0) m: F/m = (1e-4, 0, 0), alpha = (0, 0, 1e-6), alpha x r = (0, 1e-5, 0) m/s^2.
// Coupled inertia 1e8 [[2, 1, 0], [1, 2, 0], [0, 0, 1]], tau = (300, 0, 0), r = (0, 0, 5), no
// force: alpha = 1e-6 (2, -1, 0), alpha x r = (-5e-6, -1e-5, 0) m/s^2. Rounding only (1e-18).
TEST(MicrogravityLimitsTest, RigidStationMatchesHandComputedCases) {
  RigidStation s;
  s.mass = 4e5;
  s.inertia = Eigen::Vector3d(1e8, 2e8, 4e8).asDiagonal();
  const Eigen::Vector3d a = RigidStationAcceleration(
      s, Eigen::Vector3d(40, 0, 0), Eigen::Vector3d(0, 0, 400), Eigen::Vector3d(10, 0, 0));
  EXPECT_NEAR(a.x(), 1e-4, 1e-18);
  EXPECT_NEAR(a.y(), 1e-5, 1e-18);
  EXPECT_NEAR(a.z(), 0, 1e-18);
  EXPECT_NEAR(a.x() / kMicroG, 10.19716, 1e-5);  // µg

  RigidStation coupled;
  coupled.mass = 1e5;
  coupled.inertia << 2e8, 1e8, 0, 1e8, 2e8, 0, 0, 0, 1e8;
  const Eigen::Vector3d b = RigidStationAcceleration(
      coupled, Eigen::Vector3d::Zero(), Eigen::Vector3d(300, 0, 0), Eigen::Vector3d(0, 0, 5));
  EXPECT_NEAR(b.x(), -5e-6, 1e-18);
  EXPECT_NEAR(b.y(), -1e-5, 1e-18);
  EXPECT_NEAR(b.z(), 0, 1e-18);

  Eigen::MatrixX3d forces(2, 3), moments(2, 3);
  forces << 40, 0, 0, 0, 0, 0;
  moments << 0, 0, 400, 0, 0, 0;
  const Eigen::MatrixX3d history =
      RigidStationAccelerations(s, forces, moments, Eigen::Vector3d(10, 0, 0));
  EXPECT_NEAR(history(0, 1), 1e-5, 1e-18);
  EXPECT_EQ(history.row(1).norm(), 0);
}

TEST(MicrogravityLimitsTest, RigidStationRejectsBadMassProperties) {
  const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();
  RigidStation s;
  s.inertia = Eigen::Matrix3d::Identity();
  EXPECT_THROW(RigidStationAcceleration(s, kZero, kZero, kZero), InputError);  // mass 0
  s.mass = 1;
  s.inertia(0, 0) = -1;
  EXPECT_THROW(RigidStationAcceleration(s, kZero, kZero, kZero),
               InputError);  // not positive definite
  s.inertia = Eigen::Matrix3d::Identity();
  s.inertia(0, 1) = 0.5;
  EXPECT_THROW(RigidStationAcceleration(s, kZero, kZero, kZero), InputError);  // not symmetric
}

}  // namespace
}  // namespace basereact

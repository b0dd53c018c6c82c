// One-third-octave analysis (station/spectrum.h): the base-10 bands, Parseval on synthetic signals
// (a sine at a band centre, white noise across bands), the resolution rule, the vector sum.
#include "station/spectrum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "realism/random.h"
#include "sys/errors.h"

namespace basereact {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A sine of amplitude `amplitude` at `f` Hz, `n` samples at `dt` s, phase 0.3 rad (not 0, so the
// record does not start on a zero crossing).
Eigen::VectorXd Sine(double amplitude, double f, int n, double dt) {
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x[k] = amplitude * std::sin(2 * kPi * f * k * dt + 0.3);
  return x;
}

const BandRms* FindBand(const std::vector<BandRms>& r, int index) {
  for (const BandRms& b : r) {
    if (b.band.index == index) return &b;
  }
  return nullptr;
}

TEST(SpectrumTest, BandsAreBase10WithSharedEdges) {
  const ThirdOctaveBand b0 = ThirdOctaveBandAt(0);
  EXPECT_DOUBLE_EQ(b0.center, 1);
  EXPECT_NEAR(b0.lower, 0.891251, 1e-6);  // 10^(-1/20)
  EXPECT_NEAR(b0.upper, 1.122018, 1e-6);  // 10^(+1/20)
  EXPECT_NEAR(ThirdOctaveBandAt(20).center, 100, 1e-12);
  EXPECT_NEAR(ThirdOctaveBandAt(-20).center, 0.01, 1e-15);
  EXPECT_NEAR(ThirdOctaveBandAt(3).center, 1.995262, 1e-6);  // nominal "2 Hz"

  const std::vector<ThirdOctaveBand> bands = ThirdOctaveBands(0.01, 300);
  ASSERT_EQ(bands.size(), 45u);  // n = -20 (0.01 Hz) .. 24 (251 Hz); 316 Hz is above 300
  EXPECT_EQ(bands.front().index, -20);
  EXPECT_EQ(bands.back().index, 24);
  for (size_t i = 1; i < bands.size(); ++i) {
    EXPECT_NEAR(bands[i].lower, bands[i - 1].upper, 1e-12 * bands[i].lower) << i;
  }
  EXPECT_THROW(ThirdOctaveBands(0, 1), InputError);
}

// A sine with a whole number of cycles in the interval, at a band centre, is one FFT bin: its band
// holds A / sqrt(2) and every other band nothing. Tolerance 1e-9 relative: the FFT's rounding
// (~1e-13 for N = 1e5) with margin; leakage would be orders of magnitude larger.
class SpectrumSineTest : public ::testing::TestWithParam<std::tuple<int, SpectrumWindow>> {};

TEST_P(SpectrumSineTest, GivesAmplitudeOverRootTwoInItsBand) {
  const auto [index, window] = GetParam();
  const double dt = 1e-3;
  const int n = 100000;  // T = 100 s: 0.1, 1, 10, 100 Hz make 10, 100, 1000, 10000 cycles
  const double f = std::pow(10.0, index / 10.0);
  const double amplitude = 3;
  const std::vector<BandRms> r =
      ThirdOctaveBandRms(Sine(amplitude, f, n, dt), dt, ThirdOctaveBands(0.01, 300), window);
  const BandRms* band = FindBand(r, index);
  ASSERT_NE(band, nullptr);
  EXPECT_NEAR(band->rms, amplitude / std::sqrt(2.0), 1e-9 * amplitude);
  // Hann spreads an on-bin sine over exactly three bins (k - 1, k, k + 1), all inside the band
  // here; without a window nothing leaves bin k. Either way the other bands stay empty.
  for (const BandRms& b : r) {
    if (b.band.index != index) {
      EXPECT_LT(b.rms, 1e-9 * amplitude) << b.band.index;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Spectrum, SpectrumSineTest,
                         ::testing::Combine(::testing::Values(-10, 0, 10, 20),
                                            ::testing::Values(SpectrumWindow::kRectangular,
                                                              SpectrumWindow::kHann)));

// Parseval without a window: the one-sided powers sum to the variance (mean removed), to
// rounding (1e-12 relative), for odd and even N.
TEST(SpectrumTest, ParsevalSumsToTheVariance) {
  for (int n : {1000, 1001}) {
    Rng rng(7, "spectrum-parseval");
    Eigen::VectorXd x(n);
    for (int k = 0; k < n; ++k) x[k] = 5 + rng.Normal() + 0.5 * std::sin(0.01 * k * k);
    const PowerSpectrum s = OneSidedPowerSpectrum(x, 0.002, SpectrumWindow::kRectangular);
    double sum = 0;
    for (double p : s.power) sum += p;
    const double variance = (x.array() - x.mean()).square().mean();
    EXPECT_NEAR(sum, variance, 1e-12 * variance) << n;
    EXPECT_NEAR(s.power[0], 0, 1e-20) << n;  // the mean is removed
    EXPECT_NEAR(s.df, 1 / (n * 0.002), 1e-12) << n;
    EXPECT_EQ(s.power.size(), static_cast<size_t>(n / 2 + 1)) << n;
  }
}

// White noise of variance s^2 sampled at dt has a flat one-sided spectrum over [0, 1/(2 dt)], so
// band b holds s^2 (upper - lower) / (1/(2 dt)) of the power. Bands 10 Hz .. 398 Hz of a 100-s
// record at 1 kHz hold M = 231 .. 9190 bins. Each bin's power is an exponential variable (chi^2
// with 2 degrees of freedom, relative standard deviation 1), so the band's relative standard
// deviation is 1/sqrt(M); the tolerance is 5 of those plus 1/M for the bins the edges cut.
// Seeded: deterministic; a 5-sigma band fails with probability ~1e-6 for another seed.
TEST(SpectrumTest, WhiteNoiseSplitsAcrossBandsAsTheirBandwidths) {
  const double dt = 1e-3;
  const int n = 100000;
  const double sigma = 2.5;
  Rng rng(2024, "spectrum-white-noise");
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x[k] = sigma * rng.Normal();
  const std::vector<BandRms> r = ThirdOctaveBandRms(x, dt, ThirdOctaveBands(10, 400));
  ASSERT_EQ(r.size(), 17u);  // n = 10 .. 26, all resolved (upper edge 447 Hz < 500 Hz)
  const double nyquist = 0.5 / dt;
  for (const BandRms& b : r) {
    const double expected = sigma * sigma * (b.band.upper - b.band.lower) / nyquist;
    const double bins = (b.band.upper - b.band.lower) * n * dt;
    const double tolerance = 5 / std::sqrt(bins) + 1 / bins;
    EXPECT_NEAR(b.rms * b.rms / expected, 1, tolerance) << "band " << b.band.index;
  }
}

// The rule: a band is reported when it is at least one bin wide and below Nyquist. For T = 100 s
// (bins 0.01 Hz apart) the first band so wide is 0.0501 Hz (0.0116 Hz wide; 0.0398 Hz is
// 0.0092 Hz wide); at 1 kHz the last below Nyquist is 398 Hz (upper edge 447 Hz; 501 Hz's is 562).
TEST(SpectrumTest, ReportsOnlyTheBandsTheIntervalResolves) {
  const double dt = 1e-3;
  const double duration = 100;
  EXPECT_FALSE(BandResolved(ThirdOctaveBandAt(-14), duration, dt));
  EXPECT_TRUE(BandResolved(ThirdOctaveBandAt(-13), duration, dt));
  EXPECT_TRUE(BandResolved(ThirdOctaveBandAt(26), duration, dt));
  EXPECT_FALSE(BandResolved(ThirdOctaveBandAt(27), duration, dt));
  EXPECT_FALSE(BandResolved(ThirdOctaveBandAt(-13), duration, dt, 2));  // two bins wide: no

  const std::vector<BandRms> r =
      ThirdOctaveBandRms(Sine(1, 1, 100000, dt), dt, ThirdOctaveBands(0.001, 1000));
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.front().band.index, -13);
  EXPECT_EQ(r.back().band.index, 26);
  EXPECT_EQ(r.size(), 40u);  // no holes
  for (const BandRms& b : r) EXPECT_GE(b.bins, 1) << b.band.index;
}

// The vector sum is the root-sum-square of the axes' band RMS: amplitudes 1, 2, 2 at one band
// centre give (3 / sqrt 2) there. Tolerance as the sine test.
TEST(SpectrumTest, VectorSumIsTheRootSumSquareOfTheAxes) {
  const double dt = 1e-3;
  const int n = 20000;  // 20 s: 10 Hz makes 200 cycles
  Eigen::MatrixX3d a(n, 3);
  a.col(0) = Sine(1, 10, n, dt);
  a.col(1) = Sine(2, 10, n, dt);
  a.col(2) = -Sine(2, 10, n, dt);
  const TriaxialBandRms t = ThirdOctaveBandRms3(a, dt, ThirdOctaveBands(1, 100));
  ASSERT_EQ(t.bands.size(), t.vector_sum.size());
  ASSERT_EQ(t.bands.size(), t.axis_rms.size());
  bool found = false;
  for (size_t i = 0; i < t.bands.size(); ++i) {
    if (t.bands[i].index != 10) {
      EXPECT_LT(t.vector_sum[i], 1e-9) << t.bands[i].index;
      continue;
    }
    found = true;
    EXPECT_NEAR(t.axis_rms[i][1], 2 / std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(t.vector_sum[i], 3 / std::sqrt(2.0), 1e-9);
  }
  EXPECT_TRUE(found);
}

// Why the default window is rectangular (docs/microgravity.md): a 2-s burst (a 1 Hz sine under a
// raised cosine, 10 µg crest) in a 100-s interval. Without a window its band RMS is the same at the
// interval's start and middle, and over all bands sums to the record's RMS (Parseval: 0.6124 µg);
// Hann's power correction (8/3, right for stationary signals) inflates it in the middle
// and the taper removes it at the start (RMS x 1.63 and x 0.002). Tolerances: rounding (1e-9) for
// the equalities; the Hann factors are bounded loosely (> 1.5, < 0.01), their exact values depend
// on the burst.
TEST(SpectrumTest, RectangularWindowWeighsABurstTheSameWhereverItFalls) {
  const double dt = 1e-3;
  const int n = 100000;
  const std::vector<ThirdOctaveBand> bands = ThirdOctaveBands(0.01, 300);
  double record_ms = 0;
  std::vector<double> rect_total, hann_total;
  for (double start : {0.0, 49.0}) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k) {
      const double t = k * dt - start;
      if (t >= 0 && t < 2) y[k] = 10 * std::sin(2 * kPi * t) * 0.5 * (1 - std::cos(kPi * t));
    }
    record_ms = y.squaredNorm() / n;
    for (SpectrumWindow window : {SpectrumWindow::kRectangular, SpectrumWindow::kHann}) {
      double total = 0;
      for (const BandRms& b : ThirdOctaveBandRms(y, dt, bands, window)) total += b.rms * b.rms;
      (window == SpectrumWindow::kHann ? hann_total : rect_total).push_back(total);
    }
  }
  // The reported bands (0.05-300 Hz) hold all but the bins below 0.05 Hz, which no resolved band
  // covers: 1.8e-5 of this burst's variance (measured), inside the 1e-4 tolerance.
  EXPECT_NEAR(rect_total[0], record_ms, 1e-4 * record_ms);
  EXPECT_NEAR(rect_total[1], rect_total[0], 1e-9 * rect_total[0]);
  EXPECT_NEAR(std::sqrt(rect_total[0]), 0.6124, 1e-4);
  EXPECT_LT(hann_total[0], 0.01 * rect_total[0]);  // at the start: windowed away
  EXPECT_GT(hann_total[1], 1.5 * rect_total[1]);   // in the middle: inflated by the correction
}

TEST(SpectrumTest, RejectsTooShortRecordsAndBadSpacing) {
  EXPECT_THROW(OneSidedPowerSpectrum(Eigen::VectorXd::Zero(1), 0.001), InputError);
  EXPECT_THROW(OneSidedPowerSpectrum(Eigen::VectorXd::Zero(8), 0), InputError);
}

}  // namespace
}  // namespace basereact

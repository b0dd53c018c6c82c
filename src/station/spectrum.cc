#include "station/spectrum.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "sys/errors.h"

namespace basereact {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Centres within this much of a limit, in log10, count as inside (10^(n/10) is not exact).
constexpr double kLogTolerance = 1e-9;

}  // namespace

ThirdOctaveBand ThirdOctaveBandAt(int n) {
  ThirdOctaveBand b;
  b.index = n;
  b.center = std::pow(10.0, n / 10.0);
  b.lower = b.center * std::pow(10.0, -1.0 / 20.0);
  b.upper = b.center * std::pow(10.0, 1.0 / 20.0);
  return b;
}

std::vector<ThirdOctaveBand> ThirdOctaveBands(double f_min, double f_max) {
  if (!(f_min > 0) || !(f_max >= f_min)) {
    throw InputError("one-third-octave bands: need 0 < f_min <= f_max, got " +
                     std::to_string(f_min) + " and " + std::to_string(f_max) + " Hz");
  }
  const int first = static_cast<int>(std::ceil(10 * (std::log10(f_min) - kLogTolerance)));
  const int last = static_cast<int>(std::floor(10 * (std::log10(f_max) + kLogTolerance)));
  std::vector<ThirdOctaveBand> bands;
  for (int n = first; n <= last; ++n) bands.push_back(ThirdOctaveBandAt(n));
  return bands;
}

PowerSpectrum OneSidedPowerSpectrum(const Eigen::Ref<const Eigen::VectorXd>& x, double dt,
                                    SpectrumWindow window) {
  const Eigen::Index n = x.size();
  if (n < 2 || !(dt > 0)) {
    throw InputError("power spectrum: need at least 2 samples and dt > 0, got " +
                     std::to_string(n) + " samples, dt " + std::to_string(dt) + " s");
  }
  std::vector<double> in(static_cast<size_t>(n));
  const double mean = x.mean();
  double correction = 1;  // 1 / mean(w^2)
  if (window == SpectrumWindow::kHann) {
    double sum_w2 = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double w = 0.5 * (1 - std::cos(2 * kPi * static_cast<double>(k) / n));
      in[k] = w * (x[k] - mean);
      sum_w2 += w * w;
    }
    correction = n / sum_w2;
  } else {
    for (Eigen::Index k = 0; k < n; ++k) in[k] = x[k] - mean;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> out;
  fft.fwd(out, in);

  PowerSpectrum s;
  s.df = 1 / (n * dt);
  const Eigen::Index half = n / 2;
  s.power.resize(static_cast<size_t>(half + 1));
  const double scale = correction / (static_cast<double>(n) * n);
  for (Eigen::Index k = 0; k <= half; ++k) {
    const bool unpaired = k == 0 || (n % 2 == 0 && k == half);  // DC and the Nyquist bin
    s.power[k] = (unpaired ? 1 : 2) * std::norm(out[k]) * scale;
  }
  return s;
}

bool BandResolved(const ThirdOctaveBand& band, double duration, double dt, double min_bins_wide) {
  const double nyquist = 0.5 / dt;
  return band.upper - band.lower >= min_bins_wide / duration && band.upper <= nyquist;
}

std::vector<BandRms> BandRmsFromSpectrum(const PowerSpectrum& spectrum, double dt,
                                         const std::vector<ThirdOctaveBand>& bands,
                                         double min_bins_wide) {
  const double duration = 1 / spectrum.df;
  const auto bins = static_cast<long>(spectrum.power.size());
  std::vector<BandRms> result;
  for (const ThirdOctaveBand& band : bands) {
    if (!BandResolved(band, duration, dt, min_bins_wide)) continue;
    // First bin at or above the lower edge, first bin at or above the upper edge.
    const long k0 = static_cast<long>(std::ceil(band.lower / spectrum.df));
    const long k1 = std::min(bins, static_cast<long>(std::ceil(band.upper / spectrum.df)));
    BandRms r;
    r.band = band;
    double sum = 0;
    for (long k = k0; k < k1; ++k) {
      sum += spectrum.power[k];
      ++r.bins;
    }
    r.rms = std::sqrt(sum);
    result.push_back(r);
  }
  return result;
}

std::vector<BandRms> ThirdOctaveBandRms(const Eigen::Ref<const Eigen::VectorXd>& x, double dt,
                                        const std::vector<ThirdOctaveBand>& bands,
                                        SpectrumWindow window, double min_bins_wide) {
  return BandRmsFromSpectrum(OneSidedPowerSpectrum(x, dt, window), dt, bands, min_bins_wide);
}

TriaxialBandRms ThirdOctaveBandRms3(const Eigen::Ref<const Eigen::MatrixX3d>& a, double dt,
                                    const std::vector<ThirdOctaveBand>& bands,
                                    SpectrumWindow window, double min_bins_wide) {
  TriaxialBandRms t;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd column = a.col(axis);
    const std::vector<BandRms> r = ThirdOctaveBandRms(column, dt, bands, window, min_bins_wide);
    if (axis == 0) {
      for (const BandRms& b : r) t.bands.push_back(b.band);
      t.axis_rms.assign(r.size(), Eigen::Vector3d::Zero());
    }
    for (size_t i = 0; i < r.size(); ++i) t.axis_rms[i][axis] = r[i].rms;
  }
  for (const Eigen::Vector3d& v : t.axis_rms) t.vector_sum.push_back(v.norm());
  return t;
}

}  // namespace basereact

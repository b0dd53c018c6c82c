// One-third-octave analysis of a uniformly sampled signal (docs/microgravity.md): the standard
// base-10 bands, the one-sided power spectrum of one analysis interval and the RMS per band, per
// axis and for the vector sum, as NASA's PIMS plots station accelerations against the ISS limits.
//
// Definitions (all exact, no averaging over sub-intervals):
//  - band n: centre f_n = 10^(n/10) Hz, edges f_n 10^(-1/20) and f_n 10^(+1/20) Hz; a bin belongs
//  to
//    the band when lower <= f_k < upper (half-open, so no bin is counted twice);
//  - the interval is the whole record, T = N dt; bins f_k = k / T, k = 0 .. floor(N/2);
//  - the record's mean is removed first, so the one-sided powers sum to the variance (Parseval);
//  - a band is reported only when the interval resolves it: at least `min_bins_wide` bin spacings
//    wide (upper - lower >= min_bins_wide / T, so it holds at least that many bins whatever the
//    alignment) and its upper edge at or below Nyquist, 1 / (2 dt).
#ifndef BASEREACT_STATION_SPECTRUM_H_
#define BASEREACT_STATION_SPECTRUM_H_

#include <Eigen/Core>
#include <vector>

namespace basereact {

// A base-10 one-third-octave band. Hz.
struct ThirdOctaveBand {
  int index = 0;      // n: centre 10^(n/10) Hz (n = 0: 1 Hz, n = 20: 100 Hz, n = -20: 0.01 Hz)
  double center = 0;  // Hz
  double lower = 0;   // Hz, center 10^(-1/20)
  double upper = 0;   // Hz, center 10^(+1/20)
};

// Band n. \param[in] n band index (centre 10^(n/10) Hz).
ThirdOctaveBand ThirdOctaveBandAt(int n);

// The bands whose nominal centres lie in [f_min, f_max] Hz, ascending (a centre within 1e-9 in
// log10 of a limit counts as inside, so ThirdOctaveBands(0.01, 300) starts at 0.01 Hz exactly).
// \param[in] f_min, f_max Hz, 0 < f_min <= f_max.
std::vector<ThirdOctaveBand> ThirdOctaveBands(double f_min, double f_max);

// The window applied to the record before its FFT.
//  - kRectangular (the default, ours): no taper. Parseval is exact, and a maneuver weighs the same
//    wherever it falls in the interval - right for a transient inside an interval that is quiet at
//    both ends, which is what a run with the maneuver inside the specification's interval is.
//  - kHann: w_k = (1 - cos(2 pi k / N)) / 2 (periodic), with the power (not amplitude) correction
//    1 / mean(w^2) = 8/3, so a stationary signal keeps its mean square; a transient is weighted by
//    where it falls (at the interval's edge it is windowed away). PIMS's PSD plots are annotated
//    with a Hanning window (not verified, nor the window of its one-third-octave product:
//    docs/microgravity.md).
enum class SpectrumWindow { kRectangular, kHann };

// One-sided power spectrum of a record. power[k] is the mean-square content of bin k (signal
// units squared): 2 |X_k|^2 / N^2 for 0 < k < N/2, |X_k|^2 / N^2 at k = 0 and at k = N/2 (N even),
// X the DFT of the windowed, mean-removed record times the window's power correction. Without a
// window the powers sum to the record's variance exactly; power[0] is 0 (mean removed).
struct PowerSpectrum {
  double df = 0;              // bin spacing 1 / (N dt), Hz
  std::vector<double> power;  // floor(N/2) + 1 bins, bin k at k df Hz
};

// \param[in] x the record (dim N >= 2 samples). \param[in] dt sample spacing, s (> 0).
// Throws InputError on N < 2 or dt <= 0.
PowerSpectrum OneSidedPowerSpectrum(const Eigen::Ref<const Eigen::VectorXd>& x, double dt,
                                    SpectrumWindow window = SpectrumWindow::kRectangular);

// Whether a record of duration T = N dt (s) sampled at dt (s) resolves `band` (rule above).
bool BandResolved(const ThirdOctaveBand& band, double duration, double dt,
                  double min_bins_wide = 1);

// Band RMS of one signal: for each band resolved by the record, sqrt of the sum of the one-sided
// powers of the bins in it (signal units).
struct BandRms {
  ThirdOctaveBand band;
  int bins = 0;    // FFT bins in the band
  double rms = 0;  // signal units
};

// \param[in] x the record (dim N). \param[in] dt s. \param[in] bands the candidate bands;
// unresolved ones are left out of the result (which keeps the candidates' order).
std::vector<BandRms> ThirdOctaveBandRms(const Eigen::Ref<const Eigen::VectorXd>& x, double dt,
                                        const std::vector<ThirdOctaveBand>& bands,
                                        SpectrumWindow window = SpectrumWindow::kRectangular,
                                        double min_bins_wide = 1);

// The same from an already computed spectrum (one FFT per axis, reused across band sets).
std::vector<BandRms> BandRmsFromSpectrum(const PowerSpectrum& spectrum, double dt,
                                         const std::vector<ThirdOctaveBand>& bands,
                                         double min_bins_wide = 1);

// Band RMS of a triaxial record: per axis and their vector sum, the root-sum-square of the three
// axes' band RMS (what PIMS plots as the vector magnitude of a one-third-octave spectrum).
struct TriaxialBandRms {
  std::vector<ThirdOctaveBand> bands;     // the resolved bands, ascending as given
  std::vector<Eigen::Vector3d> axis_rms;  // per band, x y z (signal units)
  std::vector<double> vector_sum;         // per band, |axis_rms| (signal units)
};

// \param[in] a the record (dim N x 3, one column per axis). Other parameters as above.
TriaxialBandRms ThirdOctaveBandRms3(const Eigen::Ref<const Eigen::MatrixX3d>& a, double dt,
                                    const std::vector<ThirdOctaveBand>& bands,
                                    SpectrumWindow window = SpectrumWindow::kRectangular,
                                    double min_bins_wide = 1);

}  // namespace basereact

#endif  // BASEREACT_STATION_SPECTRUM_H_

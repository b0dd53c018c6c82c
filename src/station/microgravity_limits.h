// The ISS microgravity requirements as the analysis checks them (docs/microgravity.md: sources,
// exact numbers, what is verified and what is not): the vibratory one-third-octave limit, the
// transient limits, a margin report per acceleration signal, and the rigid-station estimate of
// the acceleration a wrench causes at a point of a free station.
//
// Accelerations are in micro-g (µg) throughout the checks; the rigid-station estimate returns
// m/s^2 (divide by kMicroG for µg).
#ifndef BASEREACT_STATION_MICROGRAVITY_LIMITS_H_
#define BASEREACT_STATION_MICROGRAVITY_LIMITS_H_

#include <Eigen/Core>
#include <vector>

#include "station/spectrum.h"

namespace basereact {

// Standard gravity g0 (3rd CGPM, 1901), m/s^2, and one micro-g in m/s^2.
inline constexpr double kStandardGravity = 9.80665;
inline constexpr double kMicroG = 9.80665e-6;

// Vibratory requirement (SSP 41000 as PIMS quotes it): RMS acceleration per one-third-octave band
// over each 100-s interval, 0.01 to 300 Hz; the limit curve:
//   1.6 µg           for 0.01 <= f <= 0.1 Hz,
//   f x 16 µg (f Hz) for 0.1 < f <= 100 Hz,
//   1600 µg          for 100 < f <= 300 Hz.
inline constexpr double kVibratoryIntervalS = 100;
inline constexpr double kVibratoryMinHz = 0.01;
inline constexpr double kVibratoryMaxHz = 300;

// The consecutive 100-s intervals from t = 0 that hold a maneuver ending at `maneuver_end_s`
// (s): the vibratory requirement applies to each of them, so a run judged against it lasts
// VibratoryIntervals(T) x 100 s. At least 1 (every maneuver of up to 100 s: one interval).
int VibratoryIntervals(double maneuver_end_s);

// The hold after a maneuver ending at `maneuver_end_s` that fills the intervals holding it, at the
// tick dt: VibratoryIntervals(T) x 100 s - T + dt (s; the run's last tick at or past the end).
double StationHold(double maneuver_end_s, double dt);

// Transient requirement (SSP 41000 as quoted by Del Basso et al., AIAA 2003-1002), per axis:
// peak 1000 µg, and the acceleration integrated over any 10-s interval at most 10 µg s.
inline constexpr double kTransientPeakUg = 1000;
inline constexpr double kTransientIntegralUgS = 10;
inline constexpr double kTransientWindowS = 10;

// The limit curve at frequency f (µg RMS per band). \param[in] f Hz in [0.01, 300]; throws
// InputError outside it (the requirement says nothing there).
double VibratoryLimitUg(double f);

// The requirement's bands: base-10 one-third-octave bands with centres from 0.01 Hz (n = -20) to
// 251 Hz (n = 24, upper edge 282 Hz; the next band's centre, 316 Hz, is above 300 Hz).
std::vector<ThirdOctaveBand> VibratoryRequirementBands();

// A band's limit: the curve at its nominal centre, 10^(n/10) Hz (µg).
double BandLimitUg(const ThirdOctaveBand& band);

// Margin in dB of a value against its limit: 20 log10(limit / value); +inf for value 0. Positive
// when within the limit.
double MarginDb(double limit, double value);

// The largest |integral of x over any window of `window_s` s|, by the rectangle rule (sum of
// samples times dt) over windows of round(window_s / dt) samples. The signal is taken as zero
// outside the record (the station quiet before and after it), so windows clipped at either end
// count too, and a record shorter than the window gives |its whole integral|.
// \param[in] x signal (dim N). \param[in] dt s. \param[in] window_s s. Returns x units times s.
double MaxWindowIntegral(const Eigen::Ref<const Eigen::VectorXd>& x, double dt, double window_s);

// The transient check of a triaxial record (dim N x 3, µg, spacing dt s).
struct TransientMargins {
  Eigen::Vector3d peak_ug = Eigen::Vector3d::Zero();         // max |a| per axis
  Eigen::Vector3d integral_ug_s = Eigen::Vector3d::Zero();   // MaxWindowIntegral, 10 s, per axis
  Eigen::Vector3d peak_margin_db = Eigen::Vector3d::Zero();  // against 1000 µg
  Eigen::Vector3d integral_margin_db = Eigen::Vector3d::Zero();  // against 10 µg s
  double worst_margin_db = 0;                                    // the smallest of the six
  bool compliant = true;                                         // every axis within both limits
};
TransientMargins CheckTransient(const Eigen::Ref<const Eigen::MatrixX3d>& a_ug, double dt);

// One band of the vibratory check.
struct VibratoryBandMargin {
  ThirdOctaveBand band;
  Eigen::Vector3d axis_rms_ug = Eigen::Vector3d::Zero();  // per axis
  double rms_ug = 0;     // vector sum (root-sum-square of the axes), the checked value
  double limit_ug = 0;   // BandLimitUg
  double margin_db = 0;  // MarginDb(limit_ug, rms_ug)
};

struct MicrogravityCheckOptions {
  // The analysis interval the record must span (the specification's: 100 s). Not a knob to tune:
  // a longer interval dilutes a maneuver's RMS; tests use it to keep records short.
  double interval_s = kVibratoryIntervalS;
  SpectrumWindow window = SpectrumWindow::kRectangular;
  double min_bins_wide = 1;  // spectrum.h's resolution rule
};

// The margin report of one signal (an accelerometer site): the vibratory check on the resolved
// requirement bands (vector sum against the limit), the transient check, compliance.
struct MicrogravityReport {
  std::vector<VibratoryBandMargin> bands;  // resolved requirement bands, ascending
  double worst_band_margin_db = 0;         // min over bands (+inf when no band has energy)
  ThirdOctaveBand worst_band;              // where it is (the lowest such band on ties)
  bool vibratory_compliant = true;         // every band's vector sum within its limit
  TransientMargins transient;
  bool compliant = true;  // vibratory and transient
};

// \param[in] a_ug the record (dim N x 3, µg, one column per axis), spanning one analysis
// interval: N dt within dt / 2 of options.interval_s, else InputError. \param[in] dt s.
MicrogravityReport CheckMicrogravity(const Eigen::Ref<const Eigen::MatrixX3d>& a_ug, double dt,
                                     const MicrogravityCheckOptions& options = {});

// A rigid free station: mass (kg) and inertia about its CoM (kg m^2, station frame).
struct RigidStation {
  double mass = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// Acceleration (m/s^2, station frame) at the point r (m, from the station's CoM, station frame)
// of a rigid free station at rest under the wrench (force N, moment N m about the CoM, both on
// the station, station frame):
//   a = F / m + alpha x r,   alpha = I^-1 tau.
// From rest: the centripetal term w x (w x r) and the gyroscopic term I^-1 (w x I w) are dropped.
// Valid while the station's rate w stays small, |w|^2 << |alpha| (the maneuver's own induced rate
// is tiny on a station-sized body; the orbital rate's steady centripetal part is quasi-steady,
// below the 0.01 Hz where the vibratory requirement starts). Gravity gradient is not modelled.
// Throws InputError on mass <= 0 or an inertia that is not symmetric positive definite.
Eigen::Vector3d RigidStationAcceleration(const RigidStation& station, const Eigen::Vector3d& force,
                                         const Eigen::Vector3d& moment, const Eigen::Vector3d& r);

// The same for a time history: forces and moments (dim N x 3 each, rows are samples) at one
// point r; returns dim N x 3, m/s^2.
Eigen::MatrixX3d RigidStationAccelerations(const RigidStation& station,
                                           const Eigen::Ref<const Eigen::MatrixX3d>& forces,
                                           const Eigen::Ref<const Eigen::MatrixX3d>& moments,
                                           const Eigen::Vector3d& r);

}  // namespace basereact

#endif  // BASEREACT_STATION_MICROGRAVITY_LIMITS_H_

#include "station/microgravity_limits.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sys/errors.h"

namespace basereact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative slack on the curve's frequency range, so that 10^(-20/10) counts as 0.01 Hz.
constexpr double kRangeSlack = 1e-9;

std::string Num(double v) { return std::to_string(v); }

}  // namespace

double VibratoryLimitUg(double f) {
  if (!(f >= kVibratoryMinHz * (1 - kRangeSlack) && f <= kVibratoryMaxHz * (1 + kRangeSlack))) {
    throw InputError("vibratory limit: " + Num(f) + " Hz is outside the requirement's 0.01-300 Hz");
  }
  if (f <= 0.1) return 1.6;
  if (f <= 100) return 16 * f;
  return 1600;
}

std::vector<ThirdOctaveBand> VibratoryRequirementBands() {
  return ThirdOctaveBands(kVibratoryMinHz, kVibratoryMaxHz);
}

double BandLimitUg(const ThirdOctaveBand& band) { return VibratoryLimitUg(band.center); }

double MarginDb(double limit, double value) {
  if (value == 0) return kInf;
  return 20 * std::log10(limit / value);
}

double MaxWindowIntegral(const Eigen::Ref<const Eigen::VectorXd>& x, double dt, double window_s) {
  if (!(dt > 0) || !(window_s > 0)) {
    throw InputError("window integral: need dt > 0 and a window > 0, got dt " + Num(dt) +
                     " s, window " + Num(window_s) + " s");
  }
  const Eigen::Index n = x.size();
  const auto w = std::max<Eigen::Index>(1, std::llround(window_s / dt));
  // prefix[k] = dt * (x_0 + ... + x_{k-1}); a window [i, j) integrates to prefix[j] - prefix[i].
  Eigen::VectorXd prefix(n + 1);
  prefix[0] = 0;
  for (Eigen::Index k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + x[k] * dt;
  double best = 0;
  // Every window of w samples over the zero-extended signal, clipped to the record: ending at j
  // (start max(0, j - w)) or starting at i (end min(n, i + w)).
  for (Eigen::Index j = 1; j <= n; ++j) {
    best = std::max(best, std::abs(prefix[j] - prefix[std::max<Eigen::Index>(0, j - w)]));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    best = std::max(best, std::abs(prefix[std::min(n, i + w)] - prefix[i]));
  }
  return best;
}

int VibratoryIntervals(double maneuver_end_s) {
  // a maneuver ending on an interval's boundary (to a microsecond) is held by that interval
  const double k = std::ceil(maneuver_end_s / kVibratoryIntervalS - 1e-8);
  return std::max(1, static_cast<int>(k));
}

double StationHold(double maneuver_end_s, double dt) {
  return VibratoryIntervals(maneuver_end_s) * kVibratoryIntervalS - maneuver_end_s + dt;
}

TransientMargins CheckTransient(const Eigen::Ref<const Eigen::MatrixX3d>& a_ug, double dt) {
  TransientMargins t;
  t.worst_margin_db = kInf;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd column = a_ug.col(axis);
    t.peak_ug[axis] = column.size() > 0 ? column.cwiseAbs().maxCoeff() : 0;
    t.integral_ug_s[axis] = MaxWindowIntegral(column, dt, kTransientWindowS);
    t.peak_margin_db[axis] = MarginDb(kTransientPeakUg, t.peak_ug[axis]);
    t.integral_margin_db[axis] = MarginDb(kTransientIntegralUgS, t.integral_ug_s[axis]);
    t.worst_margin_db =
        std::min({t.worst_margin_db, t.peak_margin_db[axis], t.integral_margin_db[axis]});
    t.compliant = t.compliant && t.peak_ug[axis] <= kTransientPeakUg &&
                  t.integral_ug_s[axis] <= kTransientIntegralUgS;
  }
  return t;
}

MicrogravityReport CheckMicrogravity(const Eigen::Ref<const Eigen::MatrixX3d>& a_ug, double dt,
                                     const MicrogravityCheckOptions& options) {
  if (!(dt > 0)) throw InputError("microgravity check: dt must be > 0 s, got " + Num(dt));
  const double duration = static_cast<double>(a_ug.rows()) * dt;
  if (std::abs(duration - options.interval_s) > dt / 2) {
    throw InputError("microgravity check: the record spans " + Num(duration) +
                     " s; the vibratory requirement's analysis interval is " +
                     Num(options.interval_s) + " s");
  }
  MicrogravityReport report;
  const TriaxialBandRms rms = ThirdOctaveBandRms3(a_ug, dt, VibratoryRequirementBands(),
                                                  options.window, options.min_bins_wide);
  report.worst_band_margin_db = kInf;
  for (size_t i = 0; i < rms.bands.size(); ++i) {
    VibratoryBandMargin b;
    b.band = rms.bands[i];
    b.axis_rms_ug = rms.axis_rms[i];
    b.rms_ug = rms.vector_sum[i];
    b.limit_ug = BandLimitUg(b.band);
    b.margin_db = MarginDb(b.limit_ug, b.rms_ug);
    if (i == 0 || b.margin_db < report.worst_band_margin_db) {
      report.worst_band_margin_db = b.margin_db;
      report.worst_band = b.band;
    }
    report.vibratory_compliant = report.vibratory_compliant && b.rms_ug <= b.limit_ug;
    report.bands.push_back(b);
  }
  report.transient = CheckTransient(a_ug, dt);
  report.compliant = report.vibratory_compliant && report.transient.compliant;
  return report;
}

Eigen::Vector3d RigidStationAcceleration(const RigidStation& station, const Eigen::Vector3d& force,
                                         const Eigen::Vector3d& moment, const Eigen::Vector3d& r) {
  if (!(station.mass > 0)) {
    throw InputError("rigid station: mass must be > 0 kg, got " + Num(station.mass));
  }
  const Eigen::Matrix3d& inertia = station.inertia;
  const Eigen::LLT<Eigen::Matrix3d> llt(inertia);
  if (!inertia.isApprox(inertia.transpose()) || llt.info() != Eigen::Success) {
    throw InputError("rigid station: the inertia must be symmetric positive definite (kg m^2)");
  }
  const Eigen::Vector3d alpha = llt.solve(moment);  // rad/s^2
  return force / station.mass + alpha.cross(r);
}

Eigen::MatrixX3d RigidStationAccelerations(const RigidStation& station,
                                           const Eigen::Ref<const Eigen::MatrixX3d>& forces,
                                           const Eigen::Ref<const Eigen::MatrixX3d>& moments,
                                           const Eigen::Vector3d& r) {
  if (forces.rows() != moments.rows()) {
    throw InputError("rigid station: " + std::to_string(forces.rows()) + " forces but " +
                     std::to_string(moments.rows()) + " moments");
  }
  Eigen::MatrixX3d a(forces.rows(), 3);
  for (Eigen::Index k = 0; k < forces.rows(); ++k) {
    a.row(k) =
        RigidStationAcceleration(station, forces.row(k).transpose(), moments.row(k).transpose(), r)
            .transpose();
  }
  return a;
}

}  // namespace basereact

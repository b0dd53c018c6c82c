#include "station/station_monitor.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "station/microgravity_limits.h"
#include "sys/errors.h"

namespace basereact {

StationMonitor::StationMonitor(const mjModel* m, double dt, double maneuver_s,
                               StationSettings settings)
    : accelerometers_(StationAccelerometers(m)),
      sites_(StationSites(settings)),
      dt_(dt),
      maneuver_s_(maneuver_s),
      settings_(std::move(settings)),
      a_ug_(accelerometers_.size()) {}

StationMonitor::StationMonitor(double dt, double maneuver_s, StationSettings settings)
    : sites_(StationSites(settings)),
      dt_(dt),
      maneuver_s_(maneuver_s),
      settings_(std::move(settings)) {}

StationMonitor StationMonitor::RigidEstimate(double dt, double maneuver_s, StationSettings settings,
                                             const Eigen::Vector3d& mount) {
  StationMonitor e(dt, maneuver_s, std::move(settings));
  e.estimate_ = true;
  e.rigid_.mass = e.settings_.mass_kg;
  e.rigid_.inertia = Eigen::Vector3d(e.settings_.inertia_kgm2.data()).asDiagonal();
  e.mount_ = mount;
  e.com_ = mount + Eigen::Vector3d(e.settings_.com_m.data());
  for (const StationSite& site : e.sites_) {
    e.accelerometers_.push_back({site.name, -1});
    e.r_.push_back(mount + Eigen::Vector3d(site.pos.data()) - e.com_);
  }
  e.a_ug_.resize(e.sites_.size());
  return e;
}

void StationMonitor::OnSample(const Sample& s) {
  Record(s.t, s.data ? s.data->sensordata : nullptr, s.reaction);  // estimating: no data
}

void StationMonitor::OnHoldTick(const HoldTick& h) { Record(h.t, h.sensordata, h.reaction); }

void StationMonitor::Record(double t, const double* sensordata, const Wrench& reaction) {
  t_.push_back(t);
  for (size_t k = 0; k < accelerometers_.size(); ++k) {
    if (!estimate_) {
      a_ug_[k].push_back(Eigen::Vector3d(sensordata + accelerometers_[k].adr) / kMicroG);
      continue;
    }
    // the base reaction is the robot's wrench on the station, its moment about the mount
    const Eigen::Vector3d& f = reaction.force;
    const Eigen::Vector3d moment = reaction.moment + (mount_ - com_).cross(f);
    a_ug_[k].push_back(RigidStationAcceleration(rigid_, f, moment, r_[k]) / kMicroG);
  }
}

namespace {

// A site's record judged as the specification does: the vibratory requirement over each of the
// consecutive 100-s intervals that hold the maneuver (the worst of them reported), the
// transient one over all of them (a 10-s window may straddle two intervals).
struct SiteCheck {
  MicrogravityReport worst;  // the interval with the smallest band margin; compliance and
                             // transient: over every interval
  int worst_interval = 0;    // its index (starts at worst_interval x 100 s)
  double rms_ug = 0;         // |a| RMS over the worst interval
};

SiteCheck CheckSite(const std::vector<Eigen::Vector3d>& a, double dt, int intervals) {
  const long n = std::lround(kVibratoryIntervalS / dt);
  if (static_cast<long>(a.size()) < intervals * n) {
    throw RunError(
        fmt::format("station: the run ended before {:g} s", intervals * kVibratoryIntervalS));
  }
  Eigen::MatrixX3d record(intervals * n, 3);
  for (long i = 0; i < intervals * n; ++i) record.row(i) = a[i].transpose();
  SiteCheck c;
  bool vibratory_compliant = true;  // every interval
  for (int k = 0; k < intervals; ++k) {
    MicrogravityReport r = CheckMicrogravity(record.middleRows(k * n, n), dt);
    vibratory_compliant = vibratory_compliant && r.vibratory_compliant;
    if (k > 0 && !(r.worst_band_margin_db < c.worst.worst_band_margin_db)) continue;
    c.worst = std::move(r);
    c.worst_interval = k;
    double sum_sq = 0;
    for (long i = k * n; i < (k + 1) * n; ++i) sum_sq += a[i].squaredNorm();
    c.rms_ug = std::sqrt(sum_sq / static_cast<double>(n));
  }
  if (intervals > 1) c.worst.transient = CheckTransient(record, dt);
  c.worst.vibratory_compliant = vibratory_compliant;
  c.worst.compliant = vibratory_compliant && c.worst.transient.compliant;
  return c;
}

}  // namespace

nlohmann::json StationMonitor::SiteJson(size_t k) const {
  const std::vector<Eigen::Vector3d>& a = a_ug_[k];
  nlohmann::json j;
  for (const StationSite& site : sites_) {
    if (site.name == accelerometers_[k].site) j["body"] = site.body;
  }
  const SiteCheck check = CheckSite(a, dt_, VibratoryIntervals(maneuver_s_));
  const MicrogravityReport& report = check.worst;
  double peak = 0;
  for (const Eigen::Vector3d& v : a) peak = std::max(peak, v.norm());
  j["peak_ug"] = peak;
  j["rms_ug"] = check.rms_ug;
  j["worst_interval_start_s"] = check.worst_interval * kVibratoryIntervalS;
  j["worst_band_margin_db"] = report.worst_band_margin_db;
  j["worst_band_hz"] = report.worst_band.center;
  j["transient_margin_db"] = report.transient.worst_margin_db;
  j["transient_peak_ug"] = {report.transient.peak_ug[0], report.transient.peak_ug[1],
                            report.transient.peak_ug[2]};
  j["transient_integral_ug_s"] = {report.transient.integral_ug_s[0],
                                  report.transient.integral_ug_s[1],
                                  report.transient.integral_ug_s[2]};
  j["vibratory_compliant"] = report.vibratory_compliant;
  j["transient_compliant"] = report.transient.compliant;
  j["compliant"] = report.compliant;
  // residual vibration: the last tick after the maneuver with |a| above the level
  long last_above = -1;
  for (size_t i = 0; i < a.size(); ++i) {
    if (t_[i] > maneuver_s_ && a[i].norm() > settings_.settle_ug) last_above = static_cast<long>(i);
  }
  if (last_above + 1 >= static_cast<long>(a.size())) {
    j["settle_time_s"] = nullptr;  // still above the level at the end of the run
  } else {
    j["settle_time_s"] = last_above < 0 ? 0.0 : t_[last_above + 1] - maneuver_s_;
  }
  nlohmann::json bands = nlohmann::json::array();
  for (const VibratoryBandMargin& b : report.bands) {
    bands.push_back({{"center_hz", b.band.center},
                     {"rms_ug", b.rms_ug},
                     {"axis_rms_ug", {b.axis_rms_ug.x(), b.axis_rms_ug.y(), b.axis_rms_ug.z()}},
                     {"limit_ug", b.limit_ug},
                     {"margin_db", b.margin_db}});
  }
  j["bands"] = bands;
  return j;
}

nlohmann::json StationMonitor::ToJson() const {
  nlohmann::json j = {{"source", estimate_ ? "post-processed estimate: a rigid station under the "
                                             "measured base reaction (not simulated)"
                                           : "simulated: MuJoCo accelerometers"},
                      {"interval_s", kVibratoryIntervalS},
                      {"intervals", VibratoryIntervals(maneuver_s_)},
                      {"maneuver_end_s", maneuver_s_},
                      {"settle_level_ug", settings_.settle_ug},
                      {"mass_kg", settings_.mass_kg},
                      {"inertia_kgm2", settings_.inertia_kgm2},
                      {"com_m", settings_.com_m},
                      {"rack", settings_.rack}};
  if (settings_.rack != "none" && !estimate_) {
    j["rack_mass_kg"] = settings_.rack_mass_kg;
    j["rack_frequency_hz"] = RackFrequencyHz(settings_);
    j["rack_damping_ratio"] = RackDampingRatio(settings_);
  }
  nlohmann::json sites = nlohmann::json::object();
  for (size_t k = 0; k < accelerometers_.size(); ++k) {
    sites[accelerometers_[k].site] = SiteJson(k);
  }
  j["sites"] = sites;
  return j;
}

std::string StationVerdict(const nlohmann::json& station) {
  std::string line =
      fmt::format("station ({} x {:g} s, the ISS limits):", station.at("intervals").get<int>(),
                  station.at("interval_s").get<double>());
  const char* separator = " ";
  for (const auto& [name, site] : station.at("sites").items()) {
    const bool compliant = site.at("compliant").get<bool>();
    const nlohmann::json& band = site.at("worst_band_margin_db");
    line += fmt::format("{}{} {} (vibratory margin {}, transient margin {:.1f} dB)", separator,
                        name, compliant ? "complies" : "EXCEEDS",
                        band.is_number() ? fmt::format("{:.1f} dB at {:.3g} Hz", band.get<double>(),
                                                       site.at("worst_band_hz").get<double>())
                                         : std::string("none (no energy)"),
                        site.at("transient_margin_db").get<double>());
    separator = "; ";
  }
  return line;
}

}  // namespace basereact

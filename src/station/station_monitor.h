// What the laboratory feels on the station base (station/station.h): every tick's acceleration at
// each accelerometer site, in micro-g, and at the end the ISS requirements checked as the
// specification defines them (station/microgravity_limits.h): one-third-octave band RMS over each
// of the consecutive 100-s intervals from t = 0 that hold the maneuver (one for a maneuver of up
// to 100 s; VibratoryIntervals), the transient limits over all of them, and the residual
// vibration after the maneuver (how long until |a| stays below a set level).
#ifndef BASEREACT_STATION_STATION_MONITOR_H_
#define BASEREACT_STATION_STATION_MONITOR_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/runner.h"
#include "station/microgravity_limits.h"
#include "station/station.h"

namespace basereact {

class StationMonitor : public RunObserver {
 public:
  // The station base: its accelerometers, simulated.
  // \param[in] m the station model (its accelerometers "acc_<site>"), \param[in] dt the tick (s),
  // \param[in] maneuver_s when the maneuver ends (s), \param[in] settings the run's [station].
  StationMonitor(const mjModel* m, double dt, double maneuver_s, StationSettings settings);

  // The mounted base's post-processed estimate ([station] estimate = true): the sites'
  // accelerations of a rigid free station (settings' mass, inertia, CoM at com_m from the mount)
  // under the measured base reaction, RigidStationAcceleration (station/microgravity_limits.h);
  // every site is taken on that one rigid body. \param[in] mount the mount point (m, world).
  static StationMonitor RigidEstimate(double dt, double maneuver_s, StationSettings settings,
                                      const Eigen::Vector3d& mount);

  void OnSample(const Sample& sample) override;
  // A linear hold's tick: its accelerometers' readings (or, estimating, its base reaction).
  void OnHoldTick(const HoldTick& tick) override;

  // summary.json's "station": interval_s, intervals (how many the maneuver spans),
  // maneuver_end_s, settle_level_ug, the structure, and per site: body, peak_ug (largest |a|),
  // worst_interval_start_s (the interval with the smallest band margin; the band figures and
  // rms_ug are that interval's), rms_ug, worst_band_margin_db and worst_band_hz,
  // transient_margin_db (over all intervals), vibratory_compliant (every interval),
  // transient_compliant, compliant,
  // settle_time_s (null: still above the level at the end), bands [{center_hz, rms_ug,
  // limit_ug, margin_db}] (the vector sum of the axes in each resolved requirement band).
  nlohmann::json ToJson() const;

 private:
  StationMonitor(double dt, double maneuver_s, StationSettings settings);
  nlohmann::json SiteJson(size_t k) const;
  void Record(double t, const double* sensordata, const Wrench& reaction);
  std::vector<StationAccelerometer> accelerometers_;  // simulated; or, estimating:
  bool estimate_ = false;
  RigidStation rigid_;
  Eigen::Vector3d mount_ = Eigen::Vector3d::Zero(), com_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> r_;  // per site, from the station's CoM (m)
  std::vector<StationSite> sites_;
  double dt_, maneuver_s_;
  StationSettings settings_;
  std::vector<double> t_;
  std::vector<std::vector<Eigen::Vector3d>> a_ug_;  // per site, per tick
};

// One line of a station run's verdict from summary.json's "station" (StationMonitor::ToJson):
// per site, complies or EXCEEDS, its worst band margin and its transient margin.
std::string StationVerdict(const nlohmann::json& station);

}  // namespace basereact

#endif  // BASEREACT_STATION_STATION_MONITOR_H_

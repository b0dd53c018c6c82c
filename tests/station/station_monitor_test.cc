// A maneuver longer than the ISS vibratory requirement's 100-s analysis interval is judged over
// each consecutive interval that holds it (station/microgravity_limits.h VibratoryIntervals,
// station/station_monitor.h), as a station-class arm's minutes-long transfers need.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "sim/runner.h"
#include "station/microgravity_limits.h"
#include "station/station.h"
#include "station/station_monitor.h"
#include "sys/errors.h"

namespace basereact {
namespace {

TEST(StationIntervals, AManeuverSpansTheIntervalsThatHoldIt) {
  EXPECT_EQ(VibratoryIntervals(0.76), 1);
  EXPECT_EQ(VibratoryIntervals(100), 1);  // ends on the boundary: held by the first
  EXPECT_EQ(VibratoryIntervals(100.5), 2);
  EXPECT_EQ(VibratoryIntervals(430), 5);
}

// The rigid-station estimate under a force at the mount along x (through the CoM, so a = F / m):
// quiet for the first 100 s, then a 1-Hz, 50-µg sinusoid (band RMS 35 µg against the 16-µg limit
// of the 1-Hz band) over the second 100 s.
nlohmann::json Judge(double maneuver_s) {
  constexpr double kDt = 0.01;
  const StationSettings settings;
  StationMonitor monitor =
      StationMonitor::RigidEstimate(kDt, maneuver_s, settings, Eigen::Vector3d::Zero());
  Sample s;
  for (long i = 0; i < 20000; ++i) {
    s.t = i * kDt;
    const double a_ug = s.t < 100 ? 0 : 50 * std::sin(2 * M_PI * s.t);
    s.reaction.force = Eigen::Vector3d(settings.mass_kg * a_ug * kMicroG, 0, 0);
    monitor.OnSample(s);
  }
  return monitor.ToJson();
}

TEST(StationIntervals, EveryIntervalHoldingTheManeuverIsJudged) {
  // a 150-s maneuver: two intervals, the second fails its 1-Hz band
  const nlohmann::json two = Judge(150);
  EXPECT_EQ(two["intervals"], 2);
  for (const auto& [name, site] : two["sites"].items()) {
    EXPECT_FALSE(site["vibratory_compliant"].get<bool>()) << name;
    EXPECT_EQ(site["worst_interval_start_s"], 100.0) << name;
    EXPECT_NEAR(site["worst_band_hz"].get<double>(), 1, 0.01) << name;
    EXPECT_LT(site["worst_band_margin_db"].get<double>(), -5) << name;  // 20 log10(16 / 35)
  }
  // a 50-s maneuver: the first interval only, quiet
  const nlohmann::json one = Judge(50);
  EXPECT_EQ(one["intervals"], 1);
  for (const auto& [name, site] : one["sites"].items()) {
    EXPECT_TRUE(site["vibratory_compliant"].get<bool>()) << name;
    EXPECT_EQ(site["worst_interval_start_s"], 0.0) << name;
  }
}

TEST(StationIntervals, ARunShorterThanItsIntervalsIsAnError) {
  StationMonitor monitor =
      StationMonitor::RigidEstimate(0.01, 250, StationSettings(), Eigen::Vector3d::Zero());
  Sample s;
  for (long i = 0; i < 20000; ++i) {  // 200 s of a maneuver that needs 300
    s.t = i * 0.01;
    monitor.OnSample(s);
  }
  EXPECT_THROW(monitor.ToJson(), RunError);
}

}  // namespace
}  // namespace basereact

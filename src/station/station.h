// The station base (`base = "station"`, docs/microgravity.md): the arm's base attached, instead
// of to the fixed world, to simulated structure - a free-floating station body of given mass and
// inertia, optionally with a rack between them on a compliant interface (a spring and a damper
// per axis, from a natural frequency and a damping ratio) - and accelerometer sites on the rack
// and the station, read by MuJoCo's accelerometer sensors. MuJoCo simulates it all, so the
// interface modes ring and are measured.
//
// The model is composed from the arm's mounted MJCF at the XML level (tinyxml2):
//   worldbody
//     body "station" (free joint "station_free"; inertial: mass_kg, inertia_kgm2 at com_m)
//       [body "rack" at the arm's base (slides rack_x, rack_y, rack_z and hinges rack_rx,
//        rack_ry, rack_rz, each with stiffness and damping; inertial: rack_mass_kg)]
//         body "base" ... (the arm as written)
// plus a site per [station.sites] entry and an accelerometer "acc_<site>" on it.
#ifndef BASEREACT_STATION_STATION_H_
#define BASEREACT_STATION_STATION_H_

#include <mujoco/mujoco.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace basereact {

// An accelerometer site: on body "station" or "rack", at pos (m) from the arm's base (world
// axes at t = 0; the rack's origin is the arm's base, its axes and the station's the world's).
struct StationSite {
  std::string name;
  std::string body;
  std::array<double, 3> pos = {0, 0, 0};
};

// [station]. Defaults: an assembly-complete ISS-class station (docs/microgravity.md gives the
// values' sources and what is not verified).
struct StationSettings {
  double mass_kg = 420000;                                     // assembly-complete ISS, ~420 t
  std::array<double, 3> inertia_kgm2 = {1.0e8, 1.0e8, 1.0e8};  // principal, at the CoM
  std::array<double, 3> com_m = {-10, 0, 0};  // the station's CoM from the arm's base (m, world)
  std::string rack = "none";                  // none | hard | isolated
  double rack_mass_kg = 500;
  double rack_frequency_hz = 0;   // 0: the kind's (hard 25 Hz, isolated 0.5 Hz)
  double rack_damping_ratio = 0;  // 0: the kind's (hard 0.05, isolated 0.7)
  double settle_ug = 1;           // residual vibration: settled once |a| stays below this (µg)
  // The hold after the maneuver: "linear", the linear system it is where it is one (ideal
  // hardware, no compensator: sim/linear_hold.h), simulated elsewhere; "simulate", always
  // simulated (the reference).
  std::string hold = "linear";
  // base = "mounted": also estimate the sites' accelerations of a rigid station from the
  // measured base reaction (summary "station_estimate"; post-processed, labelled so)
  bool estimate = false;
  std::vector<StationSite> sites;  // empty: the defaults (DefaultStationSites)
};

// The kind's natural frequency (Hz) and damping ratio unless set.
double RackFrequencyHz(const StationSettings& s);
double RackDampingRatio(const StationSettings& s);

// The sites of `s`: its own, or by default "near" on the body the arm is mounted on (the rack,
// else the station) at the arm's base, and "lab" on the station 5 m from the arm's base (+y).
std::vector<StationSite> StationSites(const StationSettings& s);

// Checks the settings: mass and rack mass > 0, principal moments > 0 satisfying the triangle
// inequality, rack one of none|hard|isolated, frequency >= 0, damping ratio in (0, 1] (when
// given), settle level > 0, sites with unique names (letters, digits, _) on "station" or (with a
// rack) "rack". Throws InputError naming the key, prefixed by `context`.
void CheckStationSettings(const StationSettings& s, const std::string& context);

// The composed MJCF (the layout above) of the arm's mounted model `mounted_file` (its base
// welded to the world: no joint on body "base"). The spring constants of the rack's interface
// come from the natural frequency f and damping ratio z of the rack with what it carries
// (m = rack + arm; I likewise, about the rack's origin): k = m (2 pi f)^2, c = 2 z m (2 pi f)
// per slide, k = I (2 pi f)^2, c = 2 z I (2 pi f) per hinge. Throws InputError when the file
// cannot be read, has no body "base" directly in the worldbody, or a joint on it.
std::string StationModelXml(const std::filesystem::path& mounted_file, const StationSettings& s);

// A station model's accelerometers: the sensors named "acc_<site>" on a site, in model order.
struct StationAccelerometer {
  std::string site;  // the site's name
  int adr = -1;      // sensordata address (3 numbers: the site frame's linear acceleration, m/s^2)
};
std::vector<StationAccelerometer> StationAccelerometers(const mjModel* m);

}  // namespace basereact

#endif  // BASEREACT_STATION_STATION_H_

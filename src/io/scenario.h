// Scenarios: model + base + task + initial configuration + planner + options, one TOML file
// each (scenarios/exampleK.toml). Every key is documented in docs/scenarios.md ("Scenario files";
// the planners' settings in docs/settings.md, generated from their declarations);
// unknown keys are errors; any key can be overridden with KEY=VALUE (dotted keys).
#ifndef BASEREACT_IO_SCENARIO_H_
#define BASEREACT_IO_SCENARIO_H_

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "compose/robot_model.h"
#include "model/compensator.h"
#include "model/kinematics.h"
#include "model/model.h"
#include "model/planner.h"
#include "model/trajectory.h"
#include "realism/realism.h"
#include "settings/registry.h"
#include "sim/controller.h"
#include "sim/runner.h"
#include "station/station.h"

namespace basereact {

// One axis of a sweep: a dotted scenario key and the values it takes, each as TOML text (what
// `--set KEY=VALUE` accepts).
struct SweepAxis {
  std::string key;                  // e.g. "plan.steps", "initial.q_deg"
  std::vector<std::string> values;  // e.g. {"10", "20", "40"}
};

// The station base's default spacing of the hold's log rows (s): the analysis reads every tick
// in memory; the log keeps the hold's shape (docs/microgravity.md).
inline constexpr double kStationHoldLogS = 0.25;

struct Scenario {
  std::string name;            // file stem, e.g. "example1"
  std::filesystem::path file;  // the TOML it came from
  toml::table table;           // effective contents (overrides applied)

  std::string description;
  std::string arm;   // model family: planar3, planar4, planar5, spatial7
  std::string base;  // mounted | floating | station
  // MJCF run (default models/<arm>_<base>[_<variant>].xml; the station base composes its model
  // from models/<arm>_mounted[_<variant>].xml, station/station.h)
  std::filesystem::path model;
  // [robot] (compose/robot_model.h, docs/robot.md): the user's MJCF composed with the project's
  // names; `model` is then the composed file (a cache under the temporary directory)
  std::optional<RobotSpec> robot;
  ComposedRobot composed;
  std::string planner;  // the strategy: an arm planner or a compensated strategy
  // Compensated strategies (planners.h): the arm planner they run, their model variant, and the
  // planner's model of the arm (key plan_model, default models/<arm>_mounted.xml).
  bool compensated = false;
  std::string arm_planner;  // == planner for arm planners
  std::string variant;
  std::filesystem::path plan_model;
  // [planners.<planner>] and [planners.<arm_planner>] parsed against their declarations, each
  // bound to its strategy (settings/registry.h; defaults where a table is absent; null in a
  // scenario assembled by hand, where the run parses them)
  std::shared_ptr<const StrategyConfig> strategy_settings, arm_planner_settings;

  // [initial]
  std::vector<double> q_deg;        // initial joint angles (deg), or
  std::vector<double> ik_seed_deg;  // seed of inverse kinematics to the task's start pose
  std::vector<int> locked;          // 1-based joints held at their initial angle

  // [task]
  TaskSpace space = TaskSpace::kPosition2d;
  std::optional<Eigen::Vector3d> start, end, displacement;  // m
  std::optional<Eigen::Vector3d> start_rpy, end_rpy;        // rad, RpyToMatrix convention
  CartesianPath::Limits limits;

  // [sim]
  double dt = 0.001;
  std::string integrator = "RK4";
  double hold = 0;          // s; on the station base, unless given: what fills the analysis
  bool hold_given = false;  // intervals that hold the maneuver (StationHold)
  int log_every = 1;
  // log.csv's ticks of the hold after the maneuver: every hold_log_every-th (0: log_every, on the
  // station base every 0.25 s, kStationHoldLogS)
  int hold_log_every = 0;

  // [plan], [control], [floating]
  int plan_steps = 20;
  double w_force = 1, w_moment = 1;
  PathGains path_gains;  // as given: for maneuvers up to tuned_duration (ScaledPathGains)
  double tuned_duration = kTunedDurationS;  // s (model/planner.h TimeScale)
  TrackingGains tracking;
  std::optional<double> base_mass;
  std::optional<Eigen::Vector3d> base_inertia;

  // [realism] (realism/realism.h): the truth and nominal models, sensors, actuators, digital
  // control
  RealismSettings realism;

  // [station] (station/station.h): the station base's structure and accelerometer sites
  StationSettings station;

  // [sweep]: `basereact bench` runs every point of the cartesian product of these axes (in
  // file order, the last axis varying fastest); `basereact run` ignores it. An axis `seed` is
  // realism.seed
  std::vector<SweepAxis> sweep;
};

// Parses "KEY=[v1, v2, ...]" (a --sweep option; the array is TOML) into an axis. Throws
// InputError for a missing '=', a value that is not a non-empty TOML array, or a key that is
// itself "sweep".
SweepAxis ParseSweepAxis(const std::string& text);

// Built-in scenario names (scenarios/*.toml), sorted.
std::vector<std::string> BuiltinScenarios();

// A path to an existing file, or a built-in name. Throws InputError when neither.
std::filesystem::path ResolveScenario(const std::string& name_or_path);

// Reads, overrides (each "dotted.key=value"; value parsed as TOML, else taken as a string) and
// validates a scenario: every [planners.<name>] table is parsed against that strategy's settings
// declaration (nothing is built), the strategy-dependent fields (compensated, arm_planner,
// variant, the default model and plan_model) are resolved. Throws InputError naming the file.
Scenario LoadScenario(const std::string& name_or_path,
                      const std::vector<std::string>& overrides = {});

// The settings of strategy `name` parsed against its declaration from the scenario's
// [planners.<name>] (the defaults when there is no such table), bound to the strategy
// (settings/registry.h). Throws InputError naming the key and its range, or the known names.
std::shared_ptr<const StrategyConfig> ParseStrategySettings(const Scenario& scenario,
                                                            const std::string& name);

}  // namespace basereact

#endif  // BASEREACT_IO_SCENARIO_H_

// Scenarios: model + base + task + initial configuration + planner + options, one TOML file
// each (scenarios/exampleK.toml). Every key is documented in docs/scenarios.md ("Scenario files");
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

#include "core/compensator.h"
#include "core/controller.h"
#include "core/kinematics.h"
#include "core/model.h"
#include "core/planner.h"
#include "core/runner.h"
#include "core/trajectory.h"

namespace basereact {

// One axis of a sweep: a dotted scenario key and the values it takes, each as TOML text (what
// `--set KEY=VALUE` accepts).
struct SweepAxis {
  std::string key;                  // e.g. "plan.steps", "initial.q_deg"
  std::vector<std::string> values;  // e.g. {"10", "20", "40"}
};

struct Scenario {
  std::string name;             // file stem, e.g. "example1"
  std::filesystem::path file;   // the TOML it came from
  toml::table table;            // effective contents (overrides applied)

  std::string description;
  std::string arm;              // model family: planar3, planar4, planar5, spatial7
  std::string base;             // mounted | floating
  std::filesystem::path model;  // MJCF run (default models/<arm>_<base>[_<variant>].xml)
  std::string planner;          // the strategy: an arm planner or a compensated strategy
  // compensated strategies (planners.h): the arm planner they run, their model variant, and the
  // planner's model of the arm (key plan_model, default models/<arm>_mounted.xml)
  bool compensated = false;
  std::string arm_planner;      // == planner for arm planners
  std::string variant;
  std::filesystem::path plan_model;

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
  double hold = 0;
  int log_every = 1;

  // [plan], [control], [floating]
  int plan_steps = 20;
  double w_force = 1, w_moment = 1;
  PathGains path_gains;
  TrackingGains tracking;
  std::optional<double> base_mass;
  std::optional<Eigen::Vector3d> base_inertia;

  // [sweep]: `basereact bench` runs every point of the cartesian product of these axes (in
  // file order, the last axis varying fastest); `basereact run` ignores it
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
// validates a scenario, including its planners' settings. Throws InputError naming the file.
Scenario LoadScenario(const std::string& name_or_path,
                      const std::vector<std::string>& overrides = {});

// Everything a run needs, built from a scenario: the model as run, the arm index, the path, the
// planner and the run setup (which points into this object, so it is not copyable).
// Kinematic checks of PrepareRun (CheckPathKinematics): a start or path with the task
// Jacobian's smallest singular value below kSingularSigma (m/rad or rad/rad) is singular; a
// pose missed by more than kReachTolerance (m or rad) is out of reach.
inline constexpr double kSingularSigma = 1e-2;
inline constexpr double kReachTolerance = 1e-6;

struct PreparedRun {
  Scenario scenario;
  ModelPtr model;   // the simulated model
  ArmIndex arm;     // its index
  ModelPtr plan_model;  // compensated strategies: the arm alone, the planner's model
  ArmIndex plan_arm;
  std::unique_ptr<Compensator> compensator;
  std::unique_ptr<CartesianPath> path;
  std::unique_ptr<Planner> planner;
  RunSetup setup;
  Eigen::VectorXd q0;  // initial arm joint angles (rad)
  double ik_error = 0; // task error of the initial configuration when solved by IK
  double path_min_sigma = 0;  // smallest singular value of the task Jacobian along the path

  PreparedRun() = default;
  PreparedRun(const PreparedRun&) = delete;
  PreparedRun& operator=(const PreparedRun&) = delete;
};

// Loads the model, applies the scenario's options to it, solves the initial configuration and
// builds path and planner. Throws InputError on anything inconsistent.
std::unique_ptr<PreparedRun> PrepareRun(const Scenario& scenario);

}  // namespace basereact

#endif  // BASEREACT_IO_SCENARIO_H_

// Run assembly: everything a run needs, built from a parsed scenario (io/scenario.h) and its
// strategy (assembly/strategy.h): the model as run, the planner's model, the initial
// configuration, the path and the RunSetup of sim/runner.h. Layer src/assembly: above io and
// planners, below the app.
#ifndef BASEREACT_ASSEMBLY_PREPARE_RUN_H_
#define BASEREACT_ASSEMBLY_PREPARE_RUN_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "io/scenario.h"
#include "model/arm.h"
#include "model/compensator.h"
#include "model/model.h"
#include "model/planner.h"
#include "model/trajectory.h"
#include "sim/runner.h"

namespace basereact {

// Kinematic checks of PrepareRun (CheckPathKinematics): a start or path with the task
// Jacobian's smallest singular value below kSingularSigma (m/rad or rad/rad) is singular; a
// pose missed by more than kReachTolerance (m or rad) is out of reach.
inline constexpr double kSingularSigma = 1e-2;
inline constexpr double kReachTolerance = 1e-6;

// Everything a run needs: the model as run, the arm index, the path, the strategy and the run
// setup (which points into this object, so it is not copyable).
struct PreparedRun {
  Scenario scenario;    // as loaded (LoadScenario resolved model, plan_model, arm_planner, variant)
  ModelPtr model;       // the simulated model
  ArmIndex arm;         // its index
  ModelPtr plan_model;  // compensated strategies: the arm alone, the planner's model (nominal)
  ArmIndex plan_arm;
  // Realism (realism/realism.h): `model` is the truth; the nominal model is what the controller,
  // the compensator and (arm planners) the planner compute with: null in the ideal case, where
  // it is `model` itself. truth_xml: the truth's MJCF when it is not the file as written;
  // source_xml: the MJCF the nominal model was read from when it is not the file (the station
  // base's composition), else empty.
  ModelPtr nominal;
  ArmIndex nominal_arm;
  std::string truth_xml, source_xml;
  // LastParse() right after `model` was parsed (model/model.h): while it has not moved, MuJoCo
  // still holds the truth's parse and SaveModelAndScenario need not parse it again
  std::uint64_t truth_parse = 0;
  const mjModel* nominal_model() const { return nominal ? nominal.get() : model.get(); }
  std::unique_ptr<Compensator> compensator;  // Reset by Run
  std::unique_ptr<CartesianPath> path;
  std::unique_ptr<Planner> planner;
  RunSetup setup;
  Eigen::VectorXd q0;         // initial arm joint angles (rad)
  double ik_error = 0;        // task error of the initial configuration when solved by IK
  double path_min_sigma = 0;  // smallest singular value of the task Jacobian along the path

  PreparedRun() = default;
  PreparedRun(const PreparedRun&) = delete;
  PreparedRun& operator=(const PreparedRun&) = delete;
};

// Resolves and builds the strategy (once), loads the models (truth and nominal under realism)
// and applies the scenario's options to them, solves the initial configuration, builds and checks
// the path (reach, singularities) and fills the run setup. Throws InputError on anything
// inconsistent. \param[in] scenario as LoadScenario returned it (or already resolved)
std::unique_ptr<PreparedRun> PrepareRun(const Scenario& scenario);

}  // namespace basereact

#endif  // BASEREACT_ASSEMBLY_PREPARE_RUN_H_

// Planners written in Python (docs/python.md): a subclass of basereact.Planner, registered with
// basereact.register_planner, becomes a strategy of the registry (settings/registry.h) that
// scenarios, run and bench name like a built-in one. Its entry is process-local: a bench runs it
// in this process (app/run_matrix.h), since a `basereact run` child cannot see the Python session.
//
// No Python object is kept in static storage (the registry outlives the interpreter): the entry
// holds the planner's name, and the planner is made by the Python function
// basereact.planner._make(name, settings), which looks the class up in the module's own table.
#ifndef BASEREACT_PYTHON_CORE_PYTHON_PLANNER_H_
#define BASEREACT_PYTHON_CORE_PYTHON_PLANNER_H_

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "model/planner.h"
#include "model/rollout.h"
#include "settings/settings.h"

namespace basereact::python {

namespace py = pybind11;

// One setting a Python planner declares: its type follows its default (float: number, int:
// integer, bool, str).
struct PythonSetting {
  std::string key;
  std::variant<double, long, bool, std::string> default_value;
  std::string unit, doc;
  Range range;  // numbers and integers only
};

// The parsed settings of a Python planner: key -> value, in declaration order.
using PythonSettingValues =
    std::vector<std::pair<std::string, std::variant<double, long, bool, std::string>>>;

// Registers (or, for a name a Python planner already has, replaces) the Python planner `name`.
// Throws InputError for a name a built-in or C++ planner has.
// \param[in] name  as scenarios and bench name it
// \param[in] summary  one line, for list_planners
// \param[in] settings  its declared settings ([planners.NAME])
void RegisterPythonPlanner(const std::string& name, const std::string& summary,
                           std::vector<PythonSetting> settings);

// The first Python exception a Python planner raised since the last call (the run turned it into
// a RunError to stop); null when none. Taking it clears it. Call with the GIL held.
// \return the exception, to be rethrown into Python
std::unique_ptr<py::error_already_set> TakePlannerError();

// What a Python planner sees at Reset (basereact.PlannerSetup): a copy of the run's setup and a
// kinematic rollout on it; invalid once its run is over (its model is gone).
struct SetupHandle {
  PlannerSetup setup;
  std::unique_ptr<KinematicRollout> rollout;
  bool valid = true;
  // Throws RunError when the run that made it is over.
  void Check() const;
};

// A measured state at a planning instant (basereact.PlannerState).
struct StateHandle {
  PlannerState state;
};

// A plan returned by Python: JointPlan (basereact.JointPlan).
struct PlanHandle {
  JointPlan plan;
};

// Adds the classes above and RolloutPoint to module `m`.
void BindPlannerTypes(py::module_& m);

}  // namespace basereact::python

#endif  // BASEREACT_PYTHON_CORE_PYTHON_PLANNER_H_

// The explicit list of strategies, selected by name: arm planners, and compensated strategies
// (an arm planner plus a compensator on a model variant; compensated.h). To add one: a folder
// planners/<name>/ with its settings struct (Parse from Params, unknown keys rejected) and its
// Planner or Compensator subclass, and one entry in planners.cc. docs/planners.md, "Adding a planner".
#ifndef BASEREACT_PLANNERS_PLANNERS_H_
#define BASEREACT_PLANNERS_PLANNERS_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/planner.h"
#include "io/params.h"
#include "planners/compensated.h"

namespace basereact {

struct PlannerEntry {
  std::string name;
  std::string summary;  // one line, for `basereact list`
  // Builds the planner from its settings table ([planners.<name>] of a scenario); set for arm
  // planners.
  std::function<std::unique_ptr<Planner>(Params& settings)> make;
  // Builds the compensated strategy from its settings table; set for compensated strategies.
  std::function<CompensatedStrategy(Params& settings)> make_compensated;

  bool compensated() const { return static_cast<bool>(make_compensated); }
};

// Every strategy, in the order `basereact list` shows them: arm planners first.
const std::vector<PlannerEntry>& PlannerList();

// The entry named `name`; throws InputError listing the known names otherwise.
const PlannerEntry& FindPlanner(const std::string& name);

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_PLANNERS_H_

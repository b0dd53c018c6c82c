// The explicit list of planners, selected by name. To add one: a folder planners/<name>/ with
// its settings struct (Parse from Params, unknown keys rejected) and its Planner subclass, and
// one entry in planners.cc. README, "Adding a planner".
#ifndef BASEREACT_PLANNERS_PLANNERS_H_
#define BASEREACT_PLANNERS_PLANNERS_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/planner.h"
#include "io/params.h"

namespace basereact {

struct PlannerEntry {
  std::string name;
  std::string summary;  // one line, for `basereact list`
  // Builds the planner from its settings table ([planners.<name>] of a scenario).
  std::function<std::unique_ptr<Planner>(Params& settings)> make;
};

// Every planner, in the order `basereact list` shows them.
const std::vector<PlannerEntry>& PlannerList();

// The entry named `name`; throws InputError listing the known names otherwise.
const PlannerEntry& FindPlanner(const std::string& name);

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_PLANNERS_H_

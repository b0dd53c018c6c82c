#include "planners/planners.h"

#include "core/errors.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "planners/unoptimized/unoptimized.h"

namespace basereact {

const std::vector<PlannerEntry>& PlannerList() {
  static const std::vector<PlannerEntry> list = {
      {"unoptimized", "paper's non-optimal comparison: redundant joints held, the rest solve the path",
       [](Params& p) {
         return std::make_unique<UnoptimizedPlanner>(UnoptimizedSettings::Parse(p));
       }},
      {"pseudoinverse", "minimum-norm joint accelerations (Moore-Penrose), self-motion damped",
       [](Params& p) {
         return std::make_unique<PseudoinversePlanner>(PseudoinverseSettings::Parse(p));
       }},
  };
  return list;
}

const PlannerEntry& FindPlanner(const std::string& name) {
  std::string known;
  for (const PlannerEntry& e : PlannerList()) {
    if (e.name == name) return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw InputError("unknown planner '" + name + "' (known: " + known + ")");
}

}  // namespace basereact

#include "planners/planners.h"

#include "core/errors.h"
#include "planners/horizon/horizon.h"
#include "planners/local/local.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "planners/rns/rns.h"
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
      {"local", "paper's local optimization (Sec. IV.B): Ritz redundant motion, least G at step ends",
       [](Params& p) { return std::make_unique<LocalPlanner>(LocalSettings::Parse(p)); }},
      {"rns", "analytic local optimum at every tick: least base reaction on the path, self-motion damped",
       [](Params& p) { return std::make_unique<RnsPlanner>(RnsSettings::Parse(p)); }},
      {"horizon", "receding horizon: redundant motion minimizing the predicted integral of G to the end",
       [](Params& p) { return std::make_unique<HorizonPlanner>(HorizonSettings::Parse(p)); }},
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

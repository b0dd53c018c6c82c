#include "planners/planners.h"

#include "core/errors.h"
#include "planners/balancing_arm/balancing_arm.h"
#include "planners/base_actuators/base_actuators.h"
#include "planners/global/global.h"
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
       },
       nullptr},
      {"pseudoinverse", "minimum-norm joint accelerations (Moore-Penrose), self-motion damped",
       [](Params& p) {
         return std::make_unique<PseudoinversePlanner>(PseudoinverseSettings::Parse(p));
       },
       nullptr},
      {"local", "paper's local optimization (Sec. IV.B): Ritz redundant motion, least G at step ends",
       [](Params& p) { return std::make_unique<LocalPlanner>(LocalSettings::Parse(p)); },
       nullptr},
      {"rns", "analytic local optimum at every tick: least base reaction on the path, self-motion damped",
       [](Params& p) { return std::make_unique<RnsPlanner>(RnsSettings::Parse(p)); },
       nullptr},
      {"horizon", "receding horizon: redundant motion minimizing the predicted integral of G to the end",
       [](Params& p) { return std::make_unique<HorizonPlanner>(HorizonSettings::Parse(p)); },
       nullptr},
      {"global", "paper Sec. IV.A: the whole maneuver's redundant motion (B-splines) minimizing the integral of G, once",
       [](Params& p) { return MakeGlobalPlanner(p); },
       nullptr},
      {"base-actuators", "paper Sec. III: reaction wheels + proof masses (or thrusters) cancel the arm's reaction",
       nullptr,
       [](Params& p) {
         CompensatedStrategy s;
         s.common = CompensatedSettings::Parse(p);
         BaseActuatorsSettings settings = BaseActuatorsSettings::Parse(p, s.common);
         s.variant = settings.devices == "thrusters" ? "thrusters" : "devices";
         s.compensator = std::make_unique<BaseActuatorsCompensator>(settings);
         p.Finish();
         return s;
       }},
      {"balancing-arm", "paper Sec. III, Fig. 1: a counter-arm on the base cancels the arm's reaction",
       nullptr,
       [](Params& p) {
         CompensatedStrategy s;
         s.common = CompensatedSettings::Parse(p);
         s.variant = "balancing";
         s.compensator = std::make_unique<BalancingArmCompensator>(BalancingArmSettings::Parse(p, s.common));
         p.Finish();
         return s;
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

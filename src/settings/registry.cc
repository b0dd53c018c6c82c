#include "settings/registry.h"

#include "sys/errors.h"

namespace basereact {
namespace {

std::deque<PlannerEntry>& MutablePlannerList() {
  static std::deque<PlannerEntry> list;
  return list;
}

}  // namespace

std::unique_ptr<Planner> StrategyConfig::MakePlanner() const {
  throw RunError("a compensated strategy's settings make no arm planner");
}

std::unique_ptr<Compensator> StrategyConfig::MakeCompensator() const {
  throw RunError("an arm planner's settings make no compensator");
}

const std::deque<PlannerEntry>& PlannerList() { return MutablePlannerList(); }

void AddStrategy(PlannerEntry entry) {
  if (entry.name.empty()) throw InputError("RegisterPlanner: empty planner name");
  PlannerEntry* replaced = nullptr;
  for (PlannerEntry& e : MutablePlannerList()) {
    if (e.name != entry.name) continue;
    if (!e.process_local || !entry.process_local) {
      throw InputError("RegisterPlanner: planner '" + entry.name + "' exists already");
    }
    replaced = &e;
  }
  if (!entry.declaration) {
    throw InputError("RegisterPlanner: '" + entry.name + "' has no settings declaration");
  }
  if (!entry.bind) {
    throw InputError("RegisterPlanner: '" + entry.name +
                     "' has no bind (ArmPlannerEntry or CompensatedEntry make one)");
  }
  if (replaced) {
    *replaced = std::move(entry);
  } else {
    MutablePlannerList().push_back(std::move(entry));
  }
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

#include "assembly/strategy.h"

#include <any>
#include <string>
#include <utility>

#include "planners/planners.h"

namespace basereact {
namespace {

// The settings of strategy `name`: parsed at load, or parsed now for a hand-built scenario.
std::any SettingsOf(const Scenario& s, const std::string& name, const std::any& parsed) {
  return parsed.has_value() ? parsed : ParseStrategySettings(s, name);
}

}  // namespace

Strategy BuildStrategy(const Scenario& s) {
  Strategy strategy;
  if (s.compensated) {
    CompensatedStrategy c =
        FindPlanner(s.planner).make_compensated(SettingsOf(s, s.planner, s.strategy_settings));
    strategy.compensator = std::move(c.compensator);
    strategy.stop_on_saturation = c.common.stop_on_saturation;
  }
  strategy.planner =
      FindPlanner(s.arm_planner).make(SettingsOf(s, s.arm_planner, s.arm_planner_settings));
  return strategy;
}

}  // namespace basereact

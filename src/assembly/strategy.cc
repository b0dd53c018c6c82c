#include "assembly/strategy.h"

#include <memory>
#include <string>
#include <utility>

#include "settings/registry.h"

namespace basereact {
namespace {

// The settings of strategy `name`: parsed at load, or parsed now for a hand-built scenario.
std::shared_ptr<const StrategyConfig> ConfigOf(
    const Scenario& s, const std::string& name,
    const std::shared_ptr<const StrategyConfig>& parsed) {
  return parsed ? parsed : ParseStrategySettings(s, name);
}

}  // namespace

Strategy BuildStrategy(const Scenario& s) {
  Strategy strategy;
  if (s.compensated) {
    const std::shared_ptr<const StrategyConfig> c = ConfigOf(s, s.planner, s.strategy_settings);
    strategy.compensator = c->MakeCompensator();
    strategy.stop_on_saturation = c->StopOnSaturation();
  }
  strategy.planner = ConfigOf(s, s.arm_planner, s.arm_planner_settings)->MakePlanner();
  return strategy;
}

}  // namespace basereact

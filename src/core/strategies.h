/// \file
/// The strategies a scenario may name, as the scenario parser (io/scenario.h) sees them: the
/// declaration of each one's settings and, for compensated strategies, what their parsed settings
/// choose before anything is built. The registry (planners/planners.cc) defines
/// FindStrategySettings, so that parsing needs no planner header.
#ifndef BASEREACT_CORE_STRATEGIES_H_
#define BASEREACT_CORE_STRATEGIES_H_

#include <any>
#include <functional>
#include <string>

#include "core/settings.h"

namespace basereact {

/// What the scenario parser knows of one strategy.
struct StrategySettings {
  std::string name;                        ///< as scenarios name it (planner = NAME)
  const SettingsSchema* schema = nullptr;  ///< its table `[planners.NAME]`
  bool compensated = false;                ///< a compensated strategy (planners/compensated.h)
  /// Compensated strategies: the arm planner their parsed settings choose.
  std::function<std::string(const std::any& settings)> arm_planner;
  /// Compensated strategies: the model variant (models/ARM_BASE_VARIANT.xml) they choose.
  std::function<std::string(const std::any& settings)> variant;
};

/// The strategy named `name`; throws InputError listing the known names otherwise.
/// \param[in] name  the strategy's name, e.g. "pseudoinverse"
/// \return its entry (valid for the process)
const StrategySettings& FindStrategySettings(const std::string& name);

}  // namespace basereact

#endif  // BASEREACT_CORE_STRATEGIES_H_

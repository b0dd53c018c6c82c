// A scenario's strategy, built once per run from its parsed [planners.*] settings: the arm
// planner, and for a compensated strategy (planners/compensated.h) its compensator. Run assembly
// layer (src/assembly): above io and planners, below the app.
#ifndef BASEREACT_ASSEMBLY_STRATEGY_H_
#define BASEREACT_ASSEMBLY_STRATEGY_H_

#include <memory>

#include "io/scenario.h"
#include "model/compensator.h"
#include "model/planner.h"

namespace basereact {

struct Strategy {
  std::unique_ptr<Planner> planner;          // the arm planner (scenario.arm_planner)
  std::unique_ptr<Compensator> compensator;  // compensated strategies; null for arm planners
  bool stop_on_saturation = false;           // compensated: on_saturation = "stop"
};

// Builds the scenario's strategy, each part exactly once, from the settings LoadScenario parsed
// (scenario.strategy_settings, arm_planner_settings; parsed here for a scenario assembled by
// hand, where they are empty). Throws InputError naming the file on bad settings.
// \param[in] scenario as LoadScenario returned it
// \return the strategy, its compensator not yet Reset (Run resets it)
Strategy BuildStrategy(const Scenario& scenario);

}  // namespace basereact

#endif  // BASEREACT_ASSEMBLY_STRATEGY_H_

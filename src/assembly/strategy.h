// A scenario's strategy, built once per run from its [planners.*] settings: the arm planner,
// and for a compensated strategy (planners/compensated.h) its compensator; and what follows from
// the strategy in the scenario (compensated, arm_planner, variant, the default model and
// plan_model). Run assembly layer (src/assembly): above io and planners, below the app.
#ifndef BASEREACT_ASSEMBLY_STRATEGY_H_
#define BASEREACT_ASSEMBLY_STRATEGY_H_

#include <memory>

#include "core/compensator.h"
#include "core/planner.h"
#include "io/scenario.h"

namespace basereact {

struct Strategy {
  std::unique_ptr<Planner> planner;          // the arm planner (scenario.arm_planner)
  std::unique_ptr<Compensator> compensator;  // compensated strategies; null for arm planners
  bool stop_on_saturation = false;           // compensated: on_saturation = "stop"
};

// Validates every [planners.<name>] table of `scenario` (a known strategy holding only its
// settings) by building it, builds the scenario's strategy (each settings table is built exactly
// once), and fills in the strategy-dependent fields of the scenario: compensated, arm_planner,
// variant, model (default models/<arm>_<base>[_<variant>].xml) and plan_model (default
// models/<arm>_mounted.xml). Throws InputError naming the file.
// \param[in,out] scenario as LoadScenario returned it; resolved on return
// \return the strategy, its compensator not yet Reset (Run resets it)
Strategy ResolveStrategy(Scenario* scenario);

// ResolveStrategy on a copy: throws InputError when `scenario` cannot be assembled as far as its
// settings and files go (models are not loaded). For checking a run list before running it.
void CheckStrategy(const Scenario& scenario);

}  // namespace basereact

#endif  // BASEREACT_ASSEMBLY_STRATEGY_H_

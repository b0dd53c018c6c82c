/// \file
/// The built-in strategies, registered by name in the registry (settings/registry.h): arm planners,
/// and compensated strategies (an arm planner plus a compensator on a model variant;
/// compensated.h). To add one: a folder planners/NAME/ with its settings struct and its
/// declaration (settings/settings.h), its Planner or Compensator subclass, and its registration in
/// RegisterBuiltinPlanners (planners.cc); docs/settings.md is generated from the declarations
/// (`basereact list --settings --markdown`). docs/planners.md, "Adding a planner". A planner
/// written outside the tree: RegisterPlanner (docs/own-planner.md).
#ifndef BASEREACT_PLANNERS_PLANNERS_H_
#define BASEREACT_PLANNERS_PLANNERS_H_

#include <string>
#include <vector>

#include "model/planner.h"
#include "planners/compensated.h"
#include "settings/registry.h"
#include "settings/settings.h"

namespace basereact {

/// Registers the built-in strategies (the arm planners, then the compensated strategies), once
/// per process: later calls do nothing. Every program that parses scenarios calls it first (Main,
/// the test and benchmark mains, the fuzzer).
void RegisterBuiltinPlanners();

/// Adds a strategy written outside the tree (docs/own-planner.md), after the built-in ones
/// (registered first if they are not yet): FindPlanner, scenarios (planner = NAME,
/// [planners.NAME]), `list`, `run` and `bench` see it. Call it before Main (a bench's children
/// run the same binary, so they register it too). Throws InputError on an empty or known name, a
/// missing declaration, or a missing bind.
/// \param[in] entry  the strategy (ArmPlannerEntry's or CompensatedEntry's); its name must be new
void RegisterPlanner(PlannerEntry entry);

/// docs/settings.md: every built-in strategy's settings table, from the declarations.
/// \return the whole markdown document (built-in strategies and the [realism] table)
std::string SettingsDocument();

/// The [realism] settings (realism/realism.h) as listed: the default column gives the ideal and the
/// flight preset's values.
/// \return one row per [realism] key, in declaration order (default_value a note)
std::vector<SettingInfo> RealismSettingsInfo();

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_PLANNERS_H_

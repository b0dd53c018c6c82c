/// \file
/// The explicit list of strategies, selected by name: arm planners, and compensated strategies
/// (an arm planner plus a compensator on a model variant; compensated.h). To add one: a folder
/// planners/NAME/ with its settings struct and its declaration (core/settings.h), its Planner
/// or Compensator subclass, and one entry in planners.cc (docs/settings.md is generated from the
/// declarations: `basereact list --settings --markdown`). docs/planners.md, "Adding a planner".
/// A planner written outside the tree: RegisterPlanner (docs/own-planner.md).
#ifndef BASEREACT_PLANNERS_PLANNERS_H_
#define BASEREACT_PLANNERS_PLANNERS_H_

#include <any>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/settings.h"
#include "core/strategies.h"
#include "planners/compensated.h"

namespace basereact {

/// One strategy of the list: its name, its settings' declaration and how to build it.
struct PlannerEntry {
  std::string name;     ///< as scenarios and `--planners` name it, e.g. "pseudoinverse"
  std::string summary;  ///< one line, for `basereact list`
  /// The declaration of its settings (`[planners.NAME]` of a scenario); Parse gives the std::any
  /// the functions below take.
  const SettingsSchema& (*declaration)() = nullptr;
  /// Builds the planner from its parsed settings; set for arm planners.
  std::function<std::unique_ptr<Planner>(const std::any& settings)> make;
  /// Builds the compensated strategy from its parsed settings; set for compensated strategies.
  std::function<CompensatedStrategy(const std::any& settings)> make_compensated;
  /// Compensated strategies: their shared settings and model variant, nothing built.
  std::function<CompensatedSettings(const std::any& settings)> common;
  /// Compensated strategies: the model variant their parsed settings choose.
  std::function<std::string(const std::any& settings)> variant;

  /// Whether it is a compensated strategy (make_compensated set).
  /// \return true when make_compensated is set
  bool compensated() const { return static_cast<bool>(make_compensated); }
  /// The declaration of its settings.
  /// \return declaration() (a static object valid for the process)
  const SettingsSchema& settings() const { return declaration(); }
};

/// Every strategy, in the order `basereact list` shows them: the built-in arm planners first,
/// then the built-in compensated strategies, then the registered ones in registration order.
/// A deque: registering keeps earlier references valid.
/// \return the list (valid for the process; RegisterPlanner appends to it)
const std::deque<PlannerEntry>& PlannerList();

/// Adds a strategy written outside the tree (docs/own-planner.md): FindPlanner, scenarios
/// (planner = NAME, [planners.NAME]), `list`, `run` and `bench` see it. Call it before Main (a
/// bench's children run the same binary, so they register it too). Throws InputError on an empty
/// or known name, a missing declaration, or neither make nor make_compensated set.
/// \param[in] entry  the strategy (e.g. ArmPlannerEntry's); its name must be new
void RegisterPlanner(PlannerEntry entry);

/// The entry of an arm planner P (a Planner) whose constructor takes its settings S (with
/// `static const SettingsDeclaration<S>& Declaration()`).
/// \param[in] name  as scenarios and `--planners` name it
/// \param[in] summary  one line, for `basereact list`
/// \tparam P  the planner, a Planner subclass constructible from `const S&`
/// \tparam S  its settings struct
/// \return the entry: name, summary, declaration and make set
template <class P, class S>
PlannerEntry ArmPlannerEntry(std::string name, std::string summary) {
  PlannerEntry e;
  e.name = std::move(name);
  e.summary = std::move(summary);
  e.declaration = []() -> const SettingsSchema& { return S::Declaration(); };
  e.make = [](const std::any& s) -> std::unique_ptr<Planner> {
    return std::make_unique<P>(std::any_cast<const S&>(s));
  };
  return e;
}

/// The entry named `name`; throws InputError listing the known names otherwise.
/// \param[in] name  e.g. "pseudoinverse" or a registered planner's name
/// \return the entry (valid for the process: registering keeps it)
const PlannerEntry& FindPlanner(const std::string& name);

// FindStrategySettings (core/strategies.h) is defined in planners.cc from this list.

/// docs/settings.md: every built-in strategy's settings table, from the declarations.
/// \return the whole markdown document (built-in strategies and the [realism] table)
std::string SettingsDocument();

/// The [realism] settings (core/realism.h) as listed: the default column gives the ideal and the
/// flight preset's values.
/// \return one row per [realism] key, in declaration order (default_value a note)
std::vector<SettingInfo> RealismSettingsInfo();

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_PLANNERS_H_

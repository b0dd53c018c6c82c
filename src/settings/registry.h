/// \file
/// The strategy registry, at the settings level: every strategy a scenario may name (arm planners,
/// and compensated strategies: an arm planner plus a compensator on a model variant) with its
/// settings declaration and what builds it. The strategies register themselves
/// (planners/planners.h: RegisterBuiltinPlanners, RegisterPlanner); the scenario parser
/// validates a `[planners.NAME]` table through the registry without naming a strategy, and keeps
/// the parsed settings bound to their strategy (StrategyConfig), so that the run is built from
/// them without casting anything back.
#ifndef BASEREACT_SETTINGS_REGISTRY_H_
#define BASEREACT_SETTINGS_REGISTRY_H_

#include <any>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "settings/settings.h"

namespace basereact {

class Planner;      // model/planner.h
class Compensator;  // model/compensator.h

/// One strategy's parsed settings, bound to the strategy that reads them: what a scenario keeps
/// of its `[planners.NAME]` table, and what builds that strategy for a run.
class StrategyConfig {
 public:
  virtual ~StrategyConfig() = default;
  /// Arm planners: a new planner with these settings. Throws RunError for a compensated one.
  /// \return the planner, not yet Reset
  virtual std::unique_ptr<Planner> MakePlanner() const;
  /// Compensated strategies: a new compensator with these settings. Throws RunError for an arm
  /// planner.
  /// \return the compensator, not yet Reset
  virtual std::unique_ptr<Compensator> MakeCompensator() const;
  /// Compensated strategies: the arm planner these settings choose (its name).
  /// \return the name; "" for an arm planner
  virtual std::string ArmPlanner() const { return ""; }
  /// Compensated strategies: the model variant these settings choose
  /// (models/ARM_BASE_VARIANT.xml).
  /// \return the variant; "" for an arm planner
  virtual std::string Variant() const { return ""; }
  /// Compensated strategies: whether a saturated device stops the run (on_saturation = "stop").
  /// \return the choice; false for an arm planner
  virtual bool StopOnSaturation() const { return false; }
};

/// The parsed settings struct S of a strategy, held by its StrategyConfig.
/// \tparam S  the settings struct (with `static const SettingsDeclaration<S>& Declaration()`)
template <class S>
class TypedConfig : public StrategyConfig {
 public:
  /// \param[in] settings  the parsed struct
  explicit TypedConfig(S settings) : settings_(std::move(settings)) {}
  /// The parsed struct.
  /// \return the settings (valid for the config's lifetime)
  const S& settings() const { return settings_; }

 private:
  S settings_;
};

/// The settings struct S that `config` holds, or null when it holds another type.
/// \param[in] config  a strategy's parsed settings
/// \tparam S  the settings struct expected
/// \return its struct, or nullptr
template <class S>
const S* SettingsOf(const StrategyConfig& config) {
  const auto* typed = dynamic_cast<const TypedConfig<S>*>(&config);
  return typed ? &typed->settings() : nullptr;
}

/// What a strategy is: an arm planner, or a compensated strategy (an arm planner plus a
/// compensator on a model variant).
enum class StrategyKind { kArmPlanner, kCompensated };

/// One strategy of the registry.
struct PlannerEntry {
  std::string name;     ///< as scenarios and `--planners` name it, e.g. "pseudoinverse"
  std::string summary;  ///< one line, for `basereact list`
  /// The declaration of its settings (`[planners.NAME]` of a scenario); the object it returns
  /// stays valid for the process (a static, or one the entry's owner keeps).
  std::function<const SettingsSchema&()> declaration;
  /// Binds the struct the declaration parsed (SettingsSchema::Parse) to this strategy.
  std::function<std::shared_ptr<const StrategyConfig>(const std::any& parsed)> bind;
  StrategyKind kind = StrategyKind::kArmPlanner;  ///< what its config makes
  /// Known to this process only (a planner the Python module defines, python/README.md): a child
  /// process (a bench's `basereact run`) cannot build it, so a matrix runs it in this process
  /// (app/run_matrix.h). Such an entry may be replaced by another of the same name.
  bool process_local = false;

  /// Whether it is a compensated strategy (its config makes a compensator).
  /// \return kind == StrategyKind::kCompensated
  bool compensated() const { return kind == StrategyKind::kCompensated; }
  /// The declaration of its settings.
  /// \return declaration() (a static object valid for the process)
  const SettingsSchema& settings() const { return declaration(); }
};

/// The entry of a strategy whose settings S, once parsed, bind to a `Config(S, extra)` (the
/// entry templates below).
/// \param[in] name  as scenarios and `--planners` name it
/// \param[in] summary  one line, for `basereact list`
/// \param[in] kind  what Config makes
/// \param[in] extra  Config's second constructor argument (a factory or a variant function)
/// \tparam S  the settings struct (with `static const SettingsDeclaration<S>& Declaration()`)
/// \tparam Config  a `TypedConfig<S>` constructible from `(S, Extra)`
/// \tparam Extra  the type of `extra`
/// \return the entry: name, summary, declaration, bind and kind set
template <class S, class Config, class Extra>
PlannerEntry EntryOf(std::string name, std::string summary, StrategyKind kind, Extra extra) {
  PlannerEntry e;
  e.name = std::move(name);
  e.summary = std::move(summary);
  e.declaration = []() -> const SettingsSchema& { return S::Declaration(); };
  e.bind = [extra](const std::any& parsed) -> std::shared_ptr<const StrategyConfig> {
    return std::make_shared<Config>(std::any_cast<const S&>(parsed), extra);
  };
  e.kind = kind;
  return e;
}

/// The entry of an arm planner built by `make` from its settings S.
/// \param[in] name  as scenarios and `--planners` name it
/// \param[in] summary  one line, for `basereact list`
/// \param[in] make  builds the planner from its settings
/// \tparam S  its settings struct (with `static const SettingsDeclaration<S>& Declaration()`)
/// \return the entry: name, summary, declaration and bind set
template <class S>
PlannerEntry ArmPlannerEntry(std::string name, std::string summary,
                             std::unique_ptr<Planner> (*make)(const S&)) {
  class Config : public TypedConfig<S> {
   public:
    Config(S s, std::unique_ptr<Planner> (*make)(const S&))
        : TypedConfig<S>(std::move(s)), make_(make) {}
    std::unique_ptr<Planner> MakePlanner() const override { return make_(this->settings()); }

   private:
    std::unique_ptr<Planner> (*make_)(const S&);
  };
  return EntryOf<S, Config>(std::move(name), std::move(summary), StrategyKind::kArmPlanner, make);
}

/// The entry of an arm planner P whose constructor takes its settings S.
/// \param[in] name  as scenarios and `--planners` name it
/// \param[in] summary  one line, for `basereact list`
/// \tparam P  the planner, a Planner subclass constructible from `const S&`
/// \tparam S  its settings struct (with `static const SettingsDeclaration<S>& Declaration()`)
/// \return the entry: name, summary, declaration and bind set
template <class P, class S>
PlannerEntry ArmPlannerEntry(std::string name, std::string summary) {
  return ArmPlannerEntry<S>(
      std::move(name), std::move(summary),
      [](const S& s) -> std::unique_ptr<Planner> { return std::make_unique<P>(s); });
}

/// The entry of a compensated strategy: compensator C, constructible from its settings S, whose
/// member `common` holds the shared settings (planners/compensated.h: arm_planner,
/// stop_on_saturation) and whose model variant `variant` chooses.
/// \param[in] name  as scenarios and `--planners` name it
/// \param[in] summary  one line, for `basereact list`
/// \param[in] variant  the model variant the settings choose
/// \tparam C  the compensator, a Compensator subclass constructible from `const S&`
/// \tparam S  its settings struct
/// \return the entry: name, summary, declaration and bind set, kind kCompensated
template <class C, class S>
PlannerEntry CompensatedEntry(std::string name, std::string summary,
                              std::string (*variant)(const S&)) {
  class Config : public TypedConfig<S> {
   public:
    Config(S s, std::string (*variant)(const S&))
        : TypedConfig<S>(std::move(s)), variant_(variant) {}
    std::unique_ptr<Compensator> MakeCompensator() const override {
      return std::make_unique<C>(this->settings());
    }
    std::string ArmPlanner() const override { return this->settings().common.arm_planner; }
    std::string Variant() const override { return variant_(this->settings()); }
    bool StopOnSaturation() const override { return this->settings().common.stop_on_saturation; }

   private:
    std::string (*variant_)(const S&);
  };
  return EntryOf<S, Config>(std::move(name), std::move(summary), StrategyKind::kCompensated,
                            variant);
}

/// Every registered strategy, in registration order (the built-in ones first: Main registers
/// them before anything else). A deque: registering keeps earlier references valid.
/// \return the list (valid for the process)
const std::deque<PlannerEntry>& PlannerList();

/// Adds `entry` to the registry. Throws InputError on an empty or known name (a process-local
/// entry replaces a process-local one of the same name: a notebook cell run again), a missing
/// declaration or a missing bind. Call it while no scenario is being parsed or run
/// (single-threaded).
/// \param[in] entry  the strategy; its name must be new (or a process-local one's)
void AddStrategy(PlannerEntry entry);

/// The entry named `name`; throws InputError listing the known names otherwise.
/// \param[in] name  e.g. "pseudoinverse" or a registered planner's name
/// \return the entry (valid for the process: registering keeps it)
const PlannerEntry& FindPlanner(const std::string& name);

}  // namespace basereact

#endif  // BASEREACT_SETTINGS_REGISTRY_H_

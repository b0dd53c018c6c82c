#include "planners/planners.h"

#include <mutex>

#include "core/realism.h"

#include "planners/balancing_arm/balancing_arm.h"
#include "planners/base_actuators/base_actuators.h"
#include "planners/global/global.h"
#include "planners/horizon/horizon.h"
#include "planners/local/local.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "planners/rns/rns.h"
#include "planners/unoptimized/unoptimized.h"
#include "sys/errors.h"

namespace basereact {
namespace {

template <class S>
const SettingsSchema& Schema() {
  return S::Declaration();
}

// An arm planner with settings S built by `make`.
template <class S>
PlannerEntry ArmPlanner(const char* name, const char* summary,
                        std::unique_ptr<Planner> (*make)(const S&)) {
  PlannerEntry e{name, summary, &Schema<S>, nullptr, nullptr, nullptr, nullptr};
  e.make = [make](const std::any& s) { return make(std::any_cast<const S&>(s)); };
  return e;
}

// An arm planner P whose constructor takes its settings S.
template <class P, class S>
PlannerEntry ArmPlanner(const char* name, const char* summary) {
  return ArmPlanner<S>(
      name, summary, [](const S& s) -> std::unique_ptr<Planner> { return std::make_unique<P>(s); });
}

// A compensated strategy: compensator C with settings S (S::common shared, S::Variant()).
template <class C, class S>
PlannerEntry Compensated(const char* name, const char* summary, std::string (*variant)(const S&)) {
  PlannerEntry e{name, summary, &Schema<S>, nullptr, nullptr, nullptr, nullptr};
  e.common = [](const std::any& s) { return std::any_cast<const S&>(s).common; };
  e.variant = [variant](const std::any& s) { return variant(std::any_cast<const S&>(s)); };
  e.make_compensated = [variant](const std::any& any) {
    const S& s = std::any_cast<const S&>(any);
    CompensatedStrategy strategy;
    strategy.common = s.common;
    strategy.variant = variant(s);
    strategy.compensator = std::make_unique<C>(s);
    return strategy;
  };
  return e;
}

// The built-in strategies.
std::deque<PlannerEntry> BuiltinPlanners() {
  return {
      ArmPlanner<UnoptimizedPlanner, UnoptimizedSettings>(
          "unoptimized",
          "paper's non-optimal comparison: redundant joints held, the rest solve the path"),
      ArmPlanner<PseudoinversePlanner, PseudoinverseSettings>(
          "pseudoinverse", "minimum-norm joint accelerations (Moore-Penrose), self-motion damped"),
      ArmPlanner<LocalPlanner, LocalSettings>(
          "local",
          "paper's local optimization (Sec. IV.B): Ritz redundant motion, least G at step ends"),
      ArmPlanner<RnsPlanner, RnsSettings>(
          "rns",
          "analytic local optimum at every tick: least base reaction on the path, self-motion "
          "damped"),
      ArmPlanner<HorizonPlanner, HorizonSettings>(
          "horizon",
          "receding horizon: redundant motion minimizing the predicted integral of G to the end"),
      ArmPlanner<GlobalSettings>(
          "global",
          "paper Sec. IV.A: the whole maneuver's redundant motion (B-splines) minimizing the "
          "integral of G, once",
          &MakeGlobalPlanner),
      Compensated<BaseActuatorsCompensator, BaseActuatorsSettings>(
          "base-actuators",
          "paper Sec. III: reaction wheels + proof masses (or thrusters) cancel the arm's "
          "reaction",
          [](const BaseActuatorsSettings& s) { return s.Variant(); }),
      Compensated<BalancingArmCompensator, BalancingArmSettings>(
          "balancing-arm",
          "paper Sec. III, Fig. 1: a counter-arm on the base cancels the arm's reaction",
          [](const BalancingArmSettings&) { return std::string("balancing"); }),
  };
}

// The built-in strategies, then the registered ones.
std::deque<PlannerEntry>& MutablePlannerList() {
  static std::deque<PlannerEntry> list = BuiltinPlanners();
  return list;
}

// How many of the list's entries are built in (the registered ones follow).
size_t BuiltinCount() {
  static const size_t count = BuiltinPlanners().size();
  return count;
}

}  // namespace

const std::deque<PlannerEntry>& PlannerList() { return MutablePlannerList(); }

void RegisterPlanner(PlannerEntry entry) {
  if (entry.name.empty()) throw InputError("RegisterPlanner: empty planner name");
  for (const PlannerEntry& e : PlannerList()) {
    if (e.name == entry.name) {
      throw InputError("RegisterPlanner: planner '" + entry.name + "' exists already");
    }
  }
  if (!entry.declaration) {
    throw InputError("RegisterPlanner: '" + entry.name + "' has no settings declaration");
  }
  if (!entry.make && !(entry.make_compensated && entry.common && entry.variant)) {
    throw InputError("RegisterPlanner: '" + entry.name +
                     "' sets neither make nor make_compensated, common and variant");
  }
  MutablePlannerList().push_back(std::move(entry));
}

const PlannerEntry& FindPlanner(const std::string& name) {
  std::string known;
  for (const PlannerEntry& e : PlannerList()) {
    if (e.name == name) return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw InputError("unknown planner '" + name + "' (known: " + known + ")");
}

const StrategySettings& FindStrategySettings(const std::string& name) {
  // One StrategySettings per entry, in list order; extended when planners were registered
  // (under a lock: scenarios may be parsed on several threads; a deque keeps references valid).
  static std::mutex mutex;
  static std::deque<StrategySettings> list;
  std::lock_guard<std::mutex> lock(mutex);
  const std::deque<PlannerEntry>& entries = PlannerList();
  for (size_t i = list.size(); i < entries.size(); ++i) {
    const PlannerEntry& e = entries[i];
    StrategySettings s;
    s.name = e.name;
    s.schema = &e.settings();
    s.compensated = e.compensated();
    if (e.compensated()) {
      s.arm_planner = [common = e.common](const std::any& a) { return common(a).arm_planner; };
      s.variant = e.variant;
    }
    list.push_back(std::move(s));
  }
  const PlannerEntry& entry = FindPlanner(name);  // the error listing the known names
  for (const StrategySettings& s : list) {
    if (s.name == entry.name) return s;
  }
  throw InputError("unknown planner '" + name + "'");
}

std::string SettingsDocument() {
  std::string out =
      "# Planner and compensator settings\n\n"
      "Generated from the settings declarations (`basereact list --settings --markdown`); "
      "tests/settings_test.cc fails when this file is stale. A scenario sets them in the table "
      "`[planners.<name>]` (or `--set planners.<name>.<key>=<value>`); unknown keys and values "
      "out of range are errors that name the key and its range. A range rule that names "
      "another key is checked after that key.\n";
  for (size_t i = 0; i < BuiltinCount(); ++i) {
    const PlannerEntry& e = PlannerList()[i];
    out += "\n## " + e.name + "\n\n" + e.summary + ".\n\n";
    if (e.settings().Info().empty()) {
      out += "No settings.\n";
    } else {
      out += SettingsTable(e.settings(), true);
    }
  }
  out +=
      "\n## [realism]\n\n"
      "The scenario's table `[realism]` (docs/realism.md): `preset` first, then any key over "
      "the preset's values; `--set realism.<group>.<key>=<value>`. Defaults: the ideal preset, "
      "and the flight preset's value.\n\n" +
      SettingsTable(RealismSettingsInfo(), true);
  return out;
}

std::vector<SettingInfo> RealismSettingsInfo() {
  const auto& declaration = RealismSettings::Declaration();
  std::vector<SettingInfo> info = declaration.Info();
  const std::vector<SettingInfo> flight = declaration.InfoAt(RealismPreset("flight"));
  for (size_t i = 0; i < info.size(); ++i) {
    info[i].default_value =
        "`" + info[i].default_value + "`; flight `" + flight[i].default_value + "`";
    info[i].default_is_note = true;
  }
  return info;
}

}  // namespace basereact

#include "planners/planners.h"

#include <mutex>
#include <utility>
#include <vector>

#include "realism/realism.h"

#include "planners/balancing_arm/balancing_arm.h"
#include "planners/base_actuators/base_actuators.h"
#include "planners/global/global.h"
#include "planners/horizon/horizon.h"
#include "planners/local/local.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "planners/rns/rns.h"
#include "planners/unoptimized/unoptimized.h"

namespace basereact {
namespace {

// The built-in strategies, in `basereact list`'s order.
std::vector<PlannerEntry> BuiltinPlanners() {
  return {
      ArmPlannerEntry<UnoptimizedPlanner, UnoptimizedSettings>(
          "unoptimized",
          "paper's non-optimal comparison: redundant joints held, the rest solve the path"),
      ArmPlannerEntry<PseudoinversePlanner, PseudoinverseSettings>(
          "pseudoinverse", "minimum-norm joint accelerations (Moore-Penrose), self-motion damped"),
      ArmPlannerEntry<LocalPlanner, LocalSettings>(
          "local",
          "paper's local optimization (Sec. IV.B): Ritz redundant motion, least G at step ends"),
      ArmPlannerEntry<RnsPlanner, RnsSettings>(
          "rns",
          "analytic local optimum at every tick: least base reaction on the path, self-motion "
          "damped"),
      ArmPlannerEntry<HorizonPlanner, HorizonSettings>(
          "horizon",
          "receding horizon: redundant motion minimizing the predicted integral of G to the end"),
      ArmPlannerEntry<GlobalSettings>(
          "global",
          "paper Sec. IV.A: the whole maneuver's redundant motion (B-splines) minimizing the "
          "integral of G, once",
          &MakeGlobalPlanner),
      CompensatedEntry<BaseActuatorsCompensator, BaseActuatorsSettings>(
          "base-actuators",
          "paper Sec. III: reaction wheels + proof masses (or thrusters) cancel the arm's "
          "reaction",
          [](const BaseActuatorsSettings& s) { return s.Variant(); }),
      CompensatedEntry<BalancingArmCompensator, BalancingArmSettings>(
          "balancing-arm",
          "paper Sec. III, Fig. 1: a counter-arm on the base cancels the arm's reaction",
          [](const BalancingArmSettings&) { return std::string("balancing"); }),
  };
}

// How many of the list's entries are built in (the registered ones follow).
size_t BuiltinCount() {
  static const size_t count = BuiltinPlanners().size();
  return count;
}

}  // namespace

void RegisterBuiltinPlanners() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (PlannerEntry& e : BuiltinPlanners()) AddStrategy(std::move(e));
  });
}

void RegisterPlanner(PlannerEntry entry) {
  RegisterBuiltinPlanners();
  AddStrategy(std::move(entry));
}

std::string SettingsDocument() {
  std::string out =
      "# Planner and compensator settings\n\n"
      "Generated from the settings declarations (`basereact list --settings --markdown`); "
      "tests/settings/settings_test.cc fails when this file is stale. A scenario sets them in the "
      "table "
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

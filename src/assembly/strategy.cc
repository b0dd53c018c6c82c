#include "assembly/strategy.h"

#include <filesystem>
#include <string>

#include "core/build_info.h"
#include "core/errors.h"
#include "io/params.h"
#include "planners/planners.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

// The settings table of strategy `name` in the scenario (may be null).
const toml::table* StrategyTable(const Scenario& s, const std::string& name) {
  const toml::table* planners = s.table["planners"].as_table();
  return planners ? (*planners)[name].as_table() : nullptr;
}

Params StrategyParams(const Scenario& s, const std::string& name) {
  return Params(StrategyTable(s, name), s.file.string() + ": [planners." + name + "]");
}

// Each [planners.<name>] table other than the run's own (`skip_a`, `skip_b`: built for real)
// must name a strategy and hold only its settings: built once, to check them.
void CheckOtherPlannerTables(const Scenario& s, const std::string& skip_a,
                             const std::string& skip_b) {
  const toml::table* planners = s.table["planners"].as_table();
  if (!planners) return;
  for (const auto& [key, node] : *planners) {
    const std::string name(key.str());
    const PlannerEntry& entry = FindPlanner(name);
    if (name == skip_a || name == skip_b) continue;
    Params settings = StrategyParams(s, name);
    if (entry.compensated()) {
      entry.make_compensated(settings);
    } else {
      entry.make(settings);
    }
  }
}

// The compensated strategy of `s` into `strategy`; sets arm_planner and variant.
void BuildCompensated(Scenario* s, Strategy* strategy) {
  const std::string file = s->file.string();
  Params params = StrategyParams(*s, s->planner);
  CompensatedStrategy c = FindPlanner(s->planner).make_compensated(params);
  s->arm_planner = c.common.arm_planner;
  s->variant = c.variant;
  if (FindPlanner(s->arm_planner).compensated()) {
    throw InputError(file + ": [planners." + s->planner +
                     "] arm_planner must be an arm planner, not '" + s->arm_planner + "'");
  }
  if (s->variant == "thrusters" && s->base != "floating") {
    throw InputError(file +
                     ": thrusters are modelled on floating bases only (MuJoCo applies no "
                     "force from a site actuator on a welded base); use base = \"floating\"");
  }
  strategy->compensator = std::move(c.compensator);
  strategy->stop_on_saturation = c.common.stop_on_saturation;
}

// The default model and plan_model of `s` (LoadScenario kept the ones the file gives).
void ResolveModels(Scenario* s) {
  const fs::path models = fs::path(DataDirectory()) / "models";
  auto fail = [&](const char* key, const std::string& problem) {
    throw InputError(s->file.string() + ": key '" + key + "': " + problem);
  };
  if (s->model.empty()) {
    const std::string suffix = s->compensated ? "_" + s->variant : "";
    s->model = models / (s->arm + "_" + s->base + suffix + ".xml");
  }
  if (!s->compensated) {
    if (!s->plan_model.empty()) {
      fail("plan_model", "only compensated strategies (base-actuators, balancing-arm) use it");
    }
  } else if (s->plan_model.empty()) {
    if (s->arm.empty()) {
      fail("plan_model",
           "a compensated strategy with an explicit model needs plan_model "
           "(the arm alone) or arm");
    }
    s->plan_model = models / (s->arm + "_mounted.xml");
  }
}

}  // namespace

Strategy ResolveStrategy(Scenario* s) {
  Strategy strategy;
  s->compensated = FindPlanner(s->planner).compensated();
  s->arm_planner = s->planner;
  s->variant.clear();
  if (s->compensated) BuildCompensated(s, &strategy);
  CheckOtherPlannerTables(*s, s->planner, s->arm_planner);
  ResolveModels(s);
  Params params = StrategyParams(*s, s->arm_planner);
  strategy.planner = FindPlanner(s->arm_planner).make(params);
  return strategy;
}

void CheckStrategy(const Scenario& scenario) {
  Scenario copy = scenario;
  ResolveStrategy(&copy);
}

}  // namespace basereact

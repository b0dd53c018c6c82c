#include "planners/compensated.h"

#include "planners/planners.h"
#include "sys/errors.h"

namespace basereact {

const SettingsDeclaration<CompensatedSettings>& CompensatedSettings::Declaration() {
  using S = CompensatedSettings;
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("compensated")
          .String("arm_planner", &S::arm_planner,
                  "the arm planner run for the arm, by name; its settings are its own table "
                  "[planners.<arm_planner>]")
          .Rule(
              [](const S& s) -> std::string {
                try {
                  if (FindPlanner(s.arm_planner).compensated()) {
                    return "must be an arm planner, not '" + s.arm_planner + "'";
                  }
                } catch (const InputError& e) {
                  return e.what();
                }
                return "";
              },
              "an arm planner")
          .Enum("on_saturation", &S::stop_on_saturation, {{false, "continue"}, {true, "stop"}},
                "what a saturated device does to the run: it continues, or stops with that reason")
          .Include(&S::cancel, CancellationSettings::Declaration());
  return declaration;
}

}  // namespace basereact

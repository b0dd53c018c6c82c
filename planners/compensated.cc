#include "planners/compensated.h"

namespace basereact {

CompensatedSettings CompensatedSettings::Parse(Params& p) {
  CompensatedSettings s;
  s.arm_planner = p.String("arm_planner", s.arm_planner);
  std::string on_sat = p.String("on_saturation", "continue");
  if (on_sat != "continue" && on_sat != "stop") p.Fail("on_saturation", "continue or stop");
  s.stop_on_saturation = on_sat == "stop";
  s.cancel.feedback_gain = p.Number("feedback_gain", s.cancel.feedback_gain);
  if (!(s.cancel.feedback_gain >= 0 && s.cancel.feedback_gain <= 1)) {
    p.Fail("feedback_gain", "must be in [0, 1]");
  }
  s.cancel.mass_error = p.Number("mass_error", s.cancel.mass_error);
  if (!(s.cancel.mass_error > -1 && s.cancel.mass_error < 10)) p.Fail("mass_error", "must be in (-1, 10)");
  return s;
}

}  // namespace basereact

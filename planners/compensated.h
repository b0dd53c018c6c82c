/// \file
/// Settings every compensated strategy shares (paper Sec. III): `base-actuators` and
/// `balancing-arm`. Such a strategy is an arm planner for the arm plus a compensator
/// (compensator.h) for what else is on the base, run on a model variant with that hardware.
#ifndef BASEREACT_PLANNERS_COMPENSATED_H_
#define BASEREACT_PLANNERS_COMPENSATED_H_

#include <string>

#include "model/compensator.h"
#include "planners/cancellation.h"
#include "settings/settings.h"

namespace basereact {

/// The settings every compensated strategy has (its table's shared keys).
struct CompensatedSettings {
  std::string arm_planner = "unoptimized";  ///< any arm planner (planners.h), by name
  bool stop_on_saturation = false;          ///< on_saturation = "stop" | "continue"
  CancellationSettings cancel;              ///< feedback_gain

  /// arm_planner, on_saturation and feedback_gain.
  /// \return the declaration, a static object valid for the process
  static const SettingsDeclaration<CompensatedSettings>& Declaration();
};

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_COMPENSATED_H_

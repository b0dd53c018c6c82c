#include "model/planner.h"

#include <algorithm>
#include <cmath>

namespace basereact {

double TimeScale(double duration, double tuned_s) { return std::max(1.0, duration / tuned_s); }

PathGains ScaledPathGains(const PathGains& gains, double time_scale) {
  if (time_scale == 1) return gains;
  return {gains.kp / (time_scale * time_scale), gains.kd / time_scale};
}

double PlannerSetup::NextStepBoundary(double t) const {
  double step = StepLength();
  // small tolerance: a boundary that t reached up to rounding is behind us
  double i = std::floor(t / step + 1e-6) + 1;
  return i * step;
}

long PlannerSetup::StepEndTick(int i) const {
  // the same rounding as TicksUntil (rollout.h): plans end at the first tick at or after t_i
  return static_cast<long>(std::ceil(i * StepLength() / sim_dt - 1e-6)) - 1;
}

}  // namespace basereact

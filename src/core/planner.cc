#include "core/planner.h"

#include <cmath>

namespace basereact {

double PlannerSetup::NextStepBoundary(double t) const {
  double step = StepLength();
  // small tolerance: a boundary that t reached up to rounding is behind us
  double i = std::floor(t / step + 1e-6) + 1;
  return i * step;
}

}  // namespace basereact

// The iteration observer of the optimizing planners: what feeds convergence.csv.
//
// A planner begins a search (its planning instant and PlannerSetup::on_iteration, which may be
// empty), then reports each point it evaluates; the observer fills the PlannerIteration (the
// monotone best cost, the wall time since the search began) and calls the sink. Planners never
// write files: `run` turns the iterations into convergence.csv.
#ifndef BASEREACT_OPTIM_ITERATION_OBSERVER_H_
#define BASEREACT_OPTIM_ITERATION_OBSERVER_H_

#include <functional>
#include <limits>

#include "model/planner.h"

namespace basereact {
namespace optim {

// Steady-clock seconds (for wall times).
double SteadySeconds();

class IterationObserver {
 public:
  using Sink = std::function<void(const PlannerIteration&)>;

  // A new search at `plan_time` (s) reporting to `sink`; stage 1, no best cost yet.
  void Begin(Sink sink, double plan_time);
  void set_stage(int stage) { stage_ = stage; }
  int stage() const { return stage_; }
  // Seconds since Begin.
  double elapsed() const { return SteadySeconds() - start_; }

  // One evaluated point: iteration number (0 = the start), cost evaluations so far, its cost
  // and |dcost/dx| (NaN when not computed).
  void Report(int iteration, long evals, double cost,
              double gradient_norm = std::numeric_limits<double>::quiet_NaN());

 private:
  Sink sink_;
  double plan_time_ = 0, start_ = 0;
  int stage_ = 1;
  double best_ = std::numeric_limits<double>::infinity();
};

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_ITERATION_OBSERVER_H_

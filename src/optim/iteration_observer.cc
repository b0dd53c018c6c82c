#include "optim/iteration_observer.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace basereact {
namespace optim {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void IterationObserver::Begin(Sink sink, double plan_time) {
  sink_ = std::move(sink);
  plan_time_ = plan_time;
  start_ = SteadySeconds();
  stage_ = 1;
  best_ = std::numeric_limits<double>::infinity();
}

void IterationObserver::Report(int iteration, long evals, double cost, double gradient_norm) {
  if (!sink_) return;
  PlannerIteration it;
  it.plan_time = plan_time_;
  it.stage = stage_;
  it.iteration = iteration;
  it.evals = evals;
  it.cost = cost;
  it.best_cost = std::min(cost, best_);
  best_ = it.best_cost;
  it.gradient_norm = gradient_norm;
  it.wall_s = elapsed();
  sink_(it);
}

}  // namespace optim
}  // namespace basereact

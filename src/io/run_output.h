// One scenario run with its run directory: DIR/log.csv, DIR/summary.json, DIR/convergence.csv
// (optimizing planners' iterations, when they report any), DIR/model.xml (the
// model exactly as run, saved by MuJoCo) and DIR/scenario.toml (the effective scenario), so a
// run directory is self-contained and can be replayed with `basereact run DIR/scenario.toml`.
#ifndef BASEREACT_IO_RUN_OUTPUT_H_
#define BASEREACT_IO_RUN_OUTPUT_H_

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/runner.h"
#include "io/scenario.h"

namespace basereact {

struct RunOutcome {
  bool ok = false;
  int interrupted = 0;     // the stop signal that ended the run (interrupt.h), else 0
  std::string reason;
  nlohmann::json summary;  // as written to summary.json
  std::string line;        // one-line human summary
};

// Writes an optimizing planner's iterations (PlannerIteration) as CSV: plan_time, stage,
// iteration, evals, cost, best_cost, gradient_norm, wall_s (s, -, -, -, the planner's cost
// units twice, per variable unit, s).
void WriteConvergence(const std::filesystem::path& file,
                      const std::vector<PlannerIteration>& iterations);

// Prepares, runs and records `scenario` into `out` (created). Extra observers (renderers,
// tests) see the same samples. Throws InputError on bad input; a failed run returns ok = false.
RunOutcome RunScenario(const Scenario& scenario, const std::filesystem::path& out,
                       const std::vector<RunObserver*>& extra_observers = {});

}  // namespace basereact

#endif  // BASEREACT_IO_RUN_OUTPUT_H_

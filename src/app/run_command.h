// `basereact run` as a library call: the request (the command's options), the run into its
// directory, and the command itself (which prints). The command line and the Python module
// (python/_core: basereact.run) run through the same RunToDirectory, so they validate alike and
// write the same directory.
#ifndef BASEREACT_APP_RUN_COMMAND_H_
#define BASEREACT_APP_RUN_COMMAND_H_

#include <filesystem>
#include <string>
#include <vector>

#include "app/visuals.h"
#include "assembly/run_scenario.h"
#include "io/scenario.h"

namespace basereact {

// The options of `basereact run`.
struct RunRequest {
  std::string scenario;           // a scenario file, or a built-in name (example1 ...)
  std::string planner, base;      // empty: the scenario's
  std::string robot;              // --robot: an arm's MJCF, or URDF (*.urdf), for [robot]
  std::string out;                // empty: runs/<scenario>-<planner>-<base>
  std::vector<std::string> sets;  // KEY=VALUE overrides (TOML values), after planner and base
  bool quiet = false;             // no progress line, no result line
  double max_log_mb = kDefaultMaxLogMb;  // refuse a larger run directory (MB; 0: no limit)
  VisualArgs visuals;                    // frames, time-lapse, plots
};

// The scenario a request runs: its file or name loaded with the overrides planner=, base=,
// robot.mjcf= or robot.urdf= (those given), then `sets`. Throws InputError naming the key or file.
// \param[in] request  the options
// \return the effective scenario
Scenario RequestedScenario(const RunRequest& request);

// What RunToDirectory did.
struct RunToDirectoryResult {
  RunOutcome outcome;         // ok, interrupted, reason, summary (as in summary.json), line
  std::filesystem::path dir;  // where it was written
  std::string frames_error;   // --frames: why writing them failed ("" when fine)
};

// The run of `request` into its directory (DIR/log.csv, summary.json, model.xml, scenario.toml;
// assembly/run_scenario.h), with a progress line on stderr unless quiet. Throws InputError (bad
// scenario, key, camera, or a run larger than max_log_mb) before anything is written; a run that
// fails or is interrupted returns outcome.ok = false with its reason (its outputs complete up to
// there). Draws nothing after the run (RunCommand does).
// \param[in] request  the options
// \return the outcome and the directory
RunToDirectoryResult RunToDirectory(const RunRequest& request);

// `basereact run`: RunToDirectory, its result line (unless quiet), then the visuals asked for.
// \param[in] request  the options
// \return the exit status: 0 ok; 1 the run failed (or its frames could not be written);
//         128 + signal when interrupted. Bad input throws InputError (exit 2).
int RunCommand(const RunRequest& request);

}  // namespace basereact

#endif  // BASEREACT_APP_RUN_COMMAND_H_

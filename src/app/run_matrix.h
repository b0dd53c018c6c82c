// The run-matrix driver of `bench` and `reproduce`: a list of runs (RunSpec), each executed as a
// `basereact run` child process (so a crash of one run cannot take the matrix down, and a run
// past its timeout is killed), N at a time, into OUT/runs/<name>/, each read back from its
// summary.json into a ResultRow (io/results.h). A run of a process-local planner (one the Python
// module defines: settings/registry.h, PlannerEntry::process_local), which no child can build,
// runs in this process instead (RunInThisProcess), one such run at a time.
#ifndef BASEREACT_APP_RUN_MATRIX_H_
#define BASEREACT_APP_RUN_MATRIX_H_

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/results.h"
#include "sys/process.h"

namespace basereact {

// One run of a matrix.
struct RunSpec {
  int id = 0;
  std::string name;          // OUT/runs/<name>
  std::string scenario;      // the scenario's name (file stem)
  std::string file;          // its file, absolute
  int point = 0;             // sweep point
  std::string sweep;         // "key=value; ..." of the point (a seeded run's ends with its seed)
  std::optional<long> seed;  // realism.seed of a Monte Carlo bench (`bench --seeds N`)
  std::string planner, base;
  std::string strategy;  // label of the results (e.g. "local+rest"); empty: the planner
  std::vector<std::string> overrides;  // --set of every run, then the point's assignments
  std::string digest;  // FNV-1a of the run's effective scenario (file contents included)

  // The run's identity, for bench.json and its list hash (the strategy only when it is not the
  // planner, so that bench's list hash stays what it was).
  nlohmann::json ToJson() const;

  // Its scenario's overrides: `overrides`, then its planner and base.
  std::vector<std::string> ScenarioOverrides() const;
};

// The basereact executable a matrix's children run: by default this program (/proc/self/exe), so
// that a child knows every planner this front end registered (examples/my_planner); a front end
// that is not a basereact command line (the Python interpreter running basereact._core) names
// the `basereact` executable with SetChildProgram.
// \return the executable's path
std::string ChildProgram();

// Sets ChildProgram (empty: back to /proc/self/exe). Call before any matrix runs.
// \param[in] program  the path of a basereact executable
void SetChildProgram(const std::string& program);

// The command line of a child process for run `r`: `basereact COMMAND FILE --planner P --base B
// --out DIR --quiet OPTIONS... --set O...` (its overrides, but those of a process-local
// planner's table, which a child cannot parse), the program being ChildProgram().
std::vector<std::string> ChildCommandLine(const RunSpec& r, const std::string& command,
                                          const std::filesystem::path& dir,
                                          const std::vector<std::string>& options);

// FNV-1a of `text`, 16 hex digits.
std::string Fnv1a(const std::string& text);

// Loads run `r`'s scenario with its overrides (which validates every setting), so
// that bad input stops a matrix before anything runs; sets r->digest. Throws InputError
// prefixed with the run's name.
void CheckRun(RunSpec* r);

// Throws InputError when two runs would share a run directory.
void CheckUniqueNames(const std::vector<RunSpec>& runs);

nlohmann::json ReadJsonFile(const std::filesystem::path& path);

// The last non-empty line of a child's output (its error message).
std::string LastLine(const std::string& text);

// Runs jobs [0, n) on `jobs` threads; `work(i)` must be thread-safe.
void ParallelFor(int n, int jobs, const std::function<void(int)>& work);

// Whether run `r` must run in this process: its strategy is process-local (PlannerEntry).
// \param[in] r  a run of the matrix
// \return true for a process-local planner
bool RunsInThisProcess(const RunSpec& r);

// Runs `r` in this process as its child would (`basereact run ... --quiet --max-log-mb M`), one
// such run at a time (a mutex): no timeout, and a crash takes the process down. Returns what the
// child would: its exit status (0 ok, 1 failed, 2 bad input, 128 + signal interrupted) and, for
// an error, its message as `output`.
// \param[in] r  the run
// \param[in] dir  its directory
// \param[in] max_log_mb  the disk limit (MB; 0: none)
// \return exit_code and output as RunProgram's (found = true)
ProgramResult RunInThisProcess(const RunSpec& r, const std::filesystem::path& dir,
                               double max_log_mb);

struct MatrixOptions {
  int jobs = 1;              // runs at a time
  double timeout = 600;      // wall seconds per run before it is killed; 0: none
  bool resume = false;       // reuse the runs an earlier matrix into the same directory finished
  bool progress = true;      // a progress line on stderr (runs done, not ok, ETA; app/progress.h)
  double max_log_mb = 1024;  // every run's --max-log-mb (MB; 0: no limit)
};

struct MatrixResult {
  std::vector<ResultRow> rows;  // in the order of the runs given
  int resumed = 0;              // rows reused (MatrixOptions::resume)
};

// Executes `runs` into OUT/runs/<name>/ in parallel, printing a progress line as each finishes
// (with seeded runs, also how many seeds have all their runs done). Every run is a child in a
// process group of its own (sys/process.h: killed with the bench on a second signal).
// A stop request (interrupt.h) starts no new run; the running ones are asked to stop, the rows
// of the others say "interrupted". With `resume`, a run whose summary says ok or failed, from
// this build (git sha), is reused.
MatrixResult ExecuteRuns(const std::vector<const RunSpec*>& runs, const std::filesystem::path& out,
                         const MatrixOptions& options);

}  // namespace basereact

#endif  // BASEREACT_APP_RUN_MATRIX_H_

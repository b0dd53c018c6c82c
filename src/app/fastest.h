// `basereact fastest`: the shortest time-scaled maneuver of a scenario that keeps the laboratory
// within a limit (assembly/fastest.h has the search), and `bench --fastest`: that search for
// every run of a bench's matrix, side by side with the speed-up over `unoptimized`.
//
// A probe of duration T is the scenario run into OUT/probes/NN-T<T>s/ with
//   task.profile = "time-scaled", task.duration = T  (the same path, uniformly faster or slower;
//                                                     the acceleration limits lifted)
//   sim.hold = max(the scenario's, 100 s - T + dt)    (the run holds the ISS requirement's 100-s
//                                                     analysis interval)
//   sim.log_every = 10 unless --full-logs or a --set of it (the summaries are exact)
// and OUT/fastest.json records the search: the scenario's own duration T_ref (the first probe),
// every probe (duration, status, compliance, margin, worst site, directory), the answer, the last
// non-compliant duration below it, whether compliance was monotone over the probes, wall time.
#ifndef BASEREACT_APP_FASTEST_H_
#define BASEREACT_APP_FASTEST_H_

#include <filesystem>
#include <string>
#include <vector>

namespace basereact {

struct RunSpec;

// The search's options (`fastest` and `bench --fastest`).
struct FastestOptions {
  std::string limit = "iss";     // iss | peak_ug=X
  std::string site;              // empty: every site
  double tol = 0.02;             // relative bracket width
  double min_factor = 1.0 / 16;  // the shortest probe: T_ref x min_factor
  double max_factor = 16;        // the longest: min(T_ref x max_factor, the 100-s interval)
  bool full_logs = false;        // probes log every tick
  bool keep_logs = false;        // keep every probe's log.csv (default: the answer's and the
                                 // last non-compliant probe's; the others keep their summary)
  int checks = 0;                // monotonicity checks after the search (SearchOptions::checks)
};

struct FastestArgs {
  std::string scenario, planner, base = "station", out;
  std::vector<std::string> sets;
  FastestOptions options;
  bool quiet = false;
};

// Exit status: 0 a compliant duration found, 1 none up to the longest probe (reported), 2 bad
// input (before or at the first probe), 128 + signal when interrupted.
int Fastest(const FastestArgs& args);

// `bench --fastest`: one `basereact fastest` child per run of `runs` (N at a time), into
// OUT/runs/<name>/; writes OUT/fastest.csv (a row per search) and OUT/results.md (per base and
// sweep point: each strategy's fastest compliant duration and its speed-up over unoptimized's).
// Refuses (InputError) before anything runs when the estimated disk use (two kept probe logs per
// search, kSearchProbes probes' other files) exceeds max_log_mb (MB; 0: no limit).
// Returns the exit status: 0 every search found a duration, 1 otherwise, 128 + signal.
int FastestBench(const std::vector<const RunSpec*>& runs, const std::filesystem::path& out,
                 const FastestOptions& options, int jobs, double max_log_mb);

// Probes of a typical search, for the disk estimate (bracket and bisection to 2 %).
inline constexpr int kSearchProbes = 8;

}  // namespace basereact

#endif  // BASEREACT_APP_FASTEST_H_

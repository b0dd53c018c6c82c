// `basereact bench`: the head-to-head benchmark, the main job. Every scenario x sweep point x
// base x planner is one run, executed as a `basereact run` child process (so a crash of one run
// cannot take the bench down, and a run past --timeout is killed), N at a time, into
// OUT/runs/<name>/. Then:
//   OUT/results.csv   a row per run (ResultColumns; timings last), in run-list order
//   OUT/results.md    per scenario, sweep point and base: planners ranked by the cost integral
//   OUT/results.json  the rows, for --merge
//   OUT/bench.json    the run list and its hash, the shard
//   OUT/figures/      per scenario/point/base the overlaid plots; per scenario/point a
//                     time-lapse of the best arm planner
// With `--seeds N` (a Monte Carlo bench) every run is repeated under N realism seeds; results.md
// then holds the distributions per planner (io/distributions.h), OUT/distributions.csv their
// numbers, the figures a box plot of ∫G per scenario/point/base (the overlays and time-lapse
// show the first seed), and the logs are decimated (kMonteCarloLogEvery) unless full_logs.
// The run list is a pure function of the arguments, so `--shard I/N` (runs i with i mod N ==
// I - 1) splits it deterministically across machines and `--merge DIR...` rebuilds the table of
// an unsharded bench from the shards.
#ifndef BASEREACT_APP_BENCH_H_
#define BASEREACT_APP_BENCH_H_

#include <string>
#include <vector>

#include "app/fastest.h"

namespace basereact {

struct BenchArgs {
  std::vector<std::string> scenarios;  // names or files; empty: every built-in scenario
  std::string planners;                // comma-separated; empty: every planner
  std::string bases = "mounted,floating";
  std::string out = "runs/bench";
  int jobs = 0;                     // concurrent runs; 0: the number of cores
  std::string shard;                // "I/N", 1 <= I <= N; empty: the whole list
  std::vector<std::string> sweeps;  // "KEY=[v1, v2]": added to (or replacing) scenario sweeps
  std::vector<std::string> sets;    // overrides of every run
  bool figures = true;              // plots and time-lapses (not for a shard)
  double timeout = 600;             // wall seconds per run before it is killed; 0: none
  std::vector<std::string> merge;   // shard directories to merge into `out`
  bool resume = false;              // reuse the runs an earlier bench into `out` finished
  // Monte Carlo: every run under `seeds` realism seeds, S .. S + seeds - 1 with S the scenario's
  // realism.seed (0 unless set); 1: no seed dimension (the plain bench)
  int seeds = 1;
  // a Monte Carlo bench logs every kMonteCarloLogEvery-th tick (sim.log_every; a --set of it
  // wins); full_logs: every tick
  bool full_logs = false;
  bool quiet = false;        // no progress line on stderr (app/progress.h)
  double max_log_mb = 1024;  // refuse beyond this disk estimate (MB; 0: none); kDefaultMaxLogMb
  // each run a `fastest` search (app/fastest.h) instead: OUT/fastest.csv, OUT/results.md
  bool fastest = false;
  FastestOptions fastest_options;
};

// The log decimation of a Monte Carlo bench: every 10th tick (100 Hz at the default 1 ms tick).
inline constexpr int kMonteCarloLogEvery = 10;

// SIGINT / SIGTERM (interrupt.h): no new run starts, the running ones are asked to stop (their
// summaries say "interrupted"), the tables are written with what finished, and the exit status
// is 128 + the signal. `--resume` then reuses every run that finished (status ok or failed, the
// same build) and runs the rest: the same bench (list hash, which covers the scenario files'
// contents, and shard) is required.
//
// Returns the exit status: 0 all runs ok, 1 some run failed (it is in the table), 2 bad input
// (nothing run), 128 + signal when interrupted.
int Bench(const BenchArgs& args);

}  // namespace basereact

#endif  // BASEREACT_APP_BENCH_H_

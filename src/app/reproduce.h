// `basereact reproduce`: the reproduction of the paper's Section V — every example on both
// bases under every strategy, and the paper's claims (a)-(f) checked against measured numbers.
// Writes OUT/report.md (the tables and claims docs/reproduction.md quotes), OUT/results.csv (the
// rows of io/results.h, as bench writes them, with the strategy label) and one run directory per
// run under OUT/runs/. The runs are bench's (app/run_matrix.h): child processes, --jobs at a time.
#ifndef BASEREACT_APP_REPRODUCE_H_
#define BASEREACT_APP_REPRODUCE_H_

#include <string>
#include <vector>

namespace basereact {

struct ReproduceOptions {
  std::string out = "runs/section5";
  std::vector<std::string> sets;  // overrides applied to every run
  int jobs = 2;                   // runs at a time; 0: the number of cores
  double timeout = 600;           // wall seconds per run before it is killed; 0: none
};

// Returns the process exit status (0 when every run succeeded; 1 otherwise — failed runs are
// results too, and stay in the report; 128 + signal when interrupted, with no report). Throws
// InputError, before running anything, when a run's scenario does not load.
int Reproduce(const ReproduceOptions& options);

}  // namespace basereact

#endif  // BASEREACT_APP_REPRODUCE_H_

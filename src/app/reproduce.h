// `basereact reproduce`: the reproduction of the paper's Section V — every example on both
// bases under every strategy, and the paper's claims (a)-(f) checked against measured numbers.
// Writes OUT/report.md (the tables and claims docs/reproduction.md quotes), OUT/results.csv and one run
// directory per run under OUT/runs/.
#ifndef BASEREACT_APP_REPRODUCE_H_
#define BASEREACT_APP_REPRODUCE_H_

#include <string>
#include <vector>

namespace basereact {

struct ReproduceOptions {
  std::string out = "runs/section5";
  std::vector<std::string> sets;  // overrides applied to every run
};

// Returns the process exit status (0 when every run succeeded; 1 otherwise — failed runs are
// results too, and stay in the report).
int Reproduce(const ReproduceOptions& options);

}  // namespace basereact

#endif  // BASEREACT_APP_REPRODUCE_H_

// NLopt by algorithm name, one owner of the handle, every outcome a status.
//
// The one table of the NLopt algorithms the planners offer: the local ones that need nothing but
// bounds. LD_* get their gradient from the objective (the planners: forward differences,
// finite_difference.h). LN_NEWUOA is not offered: it ignores bounds (LN_NEWUOA_BOUND honours
// them). NloptSolver wraps the C API (the C++ API throws roundoff_limited and forced_stop for
// outcomes that are not errors): the objective is called through a trampoline that turns an
// exception into a forced stop and a non-finite value into kFailedEvaluation, and Minimize
// returns NLopt's result code whatever happens.
#ifndef BASEREACT_OPTIM_NLOPT_SOLVER_H_
#define BASEREACT_OPTIM_NLOPT_SOLVER_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "optim/failure.h"

namespace basereact {
namespace optim {

// NLopt result codes the planners report (nlopt.h's nlopt_result, repeated so that callers need
// not include nlopt.h).
enum NloptStatus : int {
  kNloptFailure = -1,
  kNloptSuccess = 1,
  kNloptStopvalReached = 2,
  kNloptFtolReached = 3,
  kNloptXtolReached = 4,
  kNloptMaxevalReached = 5,
  kNloptMaxtimeReached = 6,
  kNloptForcedStop = -5,
};

// The algorithm names offered (sorted).
const std::vector<std::string>& NloptAlgorithmNames();
// True when `name` is one of them.
bool IsNloptAlgorithm(const std::string& name);
// True for a gradient-based algorithm (LD_*): its objective must fill the gradient.
bool NeedsGradient(const std::string& name);
// "A, B, C": the names for an error message.
std::string NloptAlgorithmList();

// Objective f(x) (x of the solver's dimension); fills grad (same dimension) when not null.
using NloptObjective = std::function<double(const double* x, double* grad)>;

class NloptSolver {
 public:
  // \param[in] algorithm one of NloptAlgorithmNames() (std::invalid_argument otherwise).
  // \param[in] n number of variables (> 0).
  NloptSolver(const std::string& algorithm, int n);
  ~NloptSolver();
  NloptSolver(const NloptSolver&) = delete;
  NloptSolver& operator=(const NloptSolver&) = delete;

  int dimension() const { return n_; }
  const std::string& algorithm() const { return algorithm_; }

  void SetBounds(double lower, double upper);
  void SetBounds(const std::vector<double>& lower, const std::vector<double>& upper);
  // NLopt's maxeval (objective calls; gradient calls count once).
  void SetMaxEvals(int max_evals);
  void SetXtolRel(double xtol_rel);
  void SetFtolRel(double ftol_rel);
  // The derivative-free algorithms' first step, one for all variables or one each.
  void SetInitialStep(double step);
  void SetInitialStep(const std::vector<double>& step);

  // Minimizes `objective` from *x, which receives NLopt's final point; *fmin its value. Returns
  // NLopt's result code (never throws for an NLopt outcome; an exception of the objective is a
  // forced stop, a non-finite value kFailedEvaluation).
  int Minimize(const NloptObjective& objective, std::vector<double>* x, double* fmin);
  // Ends the search in progress after the current objective call (from inside the objective).
  void ForceStop();

 private:
  struct Call;
  static double Trampoline(unsigned n, const double* x, double* grad, void* data);

  std::string algorithm_;
  int n_ = 0;
  struct Handle;
  std::unique_ptr<Handle> handle_;
};

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_NLOPT_SOLVER_H_

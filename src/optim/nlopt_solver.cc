#include "optim/nlopt_solver.h"

#include <nlopt.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace basereact {
namespace optim {
namespace {

constexpr bool Same(int ours, int nlopt) { return ours == nlopt; }
static_assert(Same(kNloptFailure, NLOPT_FAILURE) && Same(kNloptSuccess, NLOPT_SUCCESS) &&
                  Same(kNloptStopvalReached, NLOPT_STOPVAL_REACHED) &&
                  Same(kNloptFtolReached, NLOPT_FTOL_REACHED) &&
                  Same(kNloptXtolReached, NLOPT_XTOL_REACHED) &&
                  Same(kNloptMaxevalReached, NLOPT_MAXEVAL_REACHED) &&
                  Same(kNloptMaxtimeReached, NLOPT_MAXTIME_REACHED) &&
                  Same(kNloptForcedStop, NLOPT_FORCED_STOP),
              "NloptStatus repeats nlopt.h's nlopt_result");

const std::map<std::string, nlopt_algorithm>& Table() {
  static const std::map<std::string, nlopt_algorithm> table = {
      {"LD_LBFGS", NLOPT_LD_LBFGS},
      {"LD_MMA", NLOPT_LD_MMA},
      {"LD_SLSQP", NLOPT_LD_SLSQP},
      {"LD_TNEWTON_PRECOND_RESTART", NLOPT_LD_TNEWTON_PRECOND_RESTART},
      {"LN_BOBYQA", NLOPT_LN_BOBYQA},
      {"LN_COBYLA", NLOPT_LN_COBYLA},
      {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD},
      {"LN_NEWUOA_BOUND", NLOPT_LN_NEWUOA_BOUND},
      {"LN_SBPLX", NLOPT_LN_SBPLX},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& NloptAlgorithmNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& entry : Table()) out.push_back(entry.first);
    return out;
  }();
  return names;
}

bool IsNloptAlgorithm(const std::string& name) { return Table().count(name) > 0; }

bool NeedsGradient(const std::string& name) { return name.rfind("LD_", 0) == 0; }

std::string NloptAlgorithmList() {
  std::string out;
  for (const std::string& name : NloptAlgorithmNames()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

struct NloptSolver::Handle {
  nlopt_opt opt = nullptr;
  ~Handle() {
    if (opt) nlopt_destroy(opt);
  }
};

// What the trampoline needs for one Minimize.
struct NloptSolver::Call {
  const NloptObjective* objective;
  NloptSolver* solver;
};

NloptSolver::NloptSolver(const std::string& algorithm, int n)
    : algorithm_(algorithm), n_(n), handle_(std::make_unique<Handle>()) {
  auto it = Table().find(algorithm);
  if (it == Table().end()) {
    throw std::invalid_argument("unknown NLopt algorithm '" + algorithm +
                                "' (known: " + NloptAlgorithmList() + ")");
  }
  if (n <= 0) throw std::invalid_argument("NLopt needs at least one variable");
  handle_->opt = nlopt_create(it->second, static_cast<unsigned>(n));
  if (!handle_->opt) throw std::runtime_error("NLopt could not create " + algorithm);
}

NloptSolver::~NloptSolver() = default;

void NloptSolver::SetBounds(double lower, double upper) {
  nlopt_set_lower_bounds1(handle_->opt, lower);
  nlopt_set_upper_bounds1(handle_->opt, upper);
}

void NloptSolver::SetBounds(const std::vector<double>& lower, const std::vector<double>& upper) {
  nlopt_set_lower_bounds(handle_->opt, lower.data());
  nlopt_set_upper_bounds(handle_->opt, upper.data());
}

void NloptSolver::SetMaxEvals(int max_evals) { nlopt_set_maxeval(handle_->opt, max_evals); }

void NloptSolver::SetXtolRel(double xtol_rel) { nlopt_set_xtol_rel(handle_->opt, xtol_rel); }

void NloptSolver::SetFtolRel(double ftol_rel) { nlopt_set_ftol_rel(handle_->opt, ftol_rel); }

void NloptSolver::SetInitialStep(double step) { nlopt_set_initial_step1(handle_->opt, step); }

void NloptSolver::SetInitialStep(const std::vector<double>& step) {
  nlopt_set_initial_step(handle_->opt, step.data());
}

double NloptSolver::Trampoline(unsigned n, const double* x, double* grad, void* data) {
  // NLopt's C code cannot unwind: nothing escapes, a failure is a value
  auto* call = static_cast<Call*>(data);
  try {
    double f = (*call->objective)(x, grad);
    if (Failed(f)) {
      if (grad) std::fill(grad, grad + n, 0.0);
      return kFailedEvaluation;
    }
    return f;
  } catch (...) {
    if (grad) std::fill(grad, grad + n, 0.0);
    call->solver->ForceStop();
    return kFailedEvaluation;
  }
}

int NloptSolver::Minimize(const NloptObjective& objective, std::vector<double>* x, double* fmin) {
  x->resize(n_);
  Call call{&objective, this};
  nlopt_set_min_objective(handle_->opt, &NloptSolver::Trampoline, &call);
  double value = 0;
  int status = nlopt_optimize(handle_->opt, x->data(), &value);
  if (fmin) *fmin = value;
  return status;
}

void NloptSolver::ForceStop() { nlopt_force_stop(handle_->opt); }

}  // namespace optim
}  // namespace basereact

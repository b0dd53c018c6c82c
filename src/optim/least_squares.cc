#include "optim/least_squares.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/NonLinearOptimization>

#include "optim/nlopt_solver.h"

namespace basereact {
namespace optim {
namespace {

// Our damping schedule.
constexpr double kInitialDamping = 1e-3;
constexpr double kDampingDown = 3, kDampingUp = 4;
constexpr double kMinDamping = 1e-9, kMaxDamping = 1e8;

// f with its evaluations counted.
struct Counted {
  const ResidualFunction& f;
  int evals = 0;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    ++evals;
    return f(x, r);
  }
};

// One damped Gauss-Newton step (Marquardt's scaling by diag H, a floor for zero columns).
Eigen::VectorXd DampedStep(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double mu) {
  const int n = static_cast<int>(g.size());
  const double floor = 1e-12 * H.diagonal().maxCoeff() + 1e-300;
  Eigen::MatrixXd A = H;
  A.diagonal() += mu * H.diagonal() + Eigen::VectorXd::Constant(n, floor);
  return -A.ldlt().solve(g);
}

}  // namespace

std::vector<std::string> LeastSquaresOrNloptNames() {
  std::vector<std::string> names = {kLevenbergMarquardt};
  for (const std::string& name : NloptAlgorithmNames()) names.push_back(name);
  return names;
}

LeastSquaresResult LevenbergMarquardt(const ResidualFunction& f, Eigen::VectorXd* x,
                                      const LeastSquaresOptions& options) {
  // its n evaluations are counted by the overload below
  JacobianFunction jacobian = [&](const Eigen::VectorXd& xj, const Eigen::VectorXd& r) {
    return ForwardDifferenceJacobian(f, xj, r, options.fd);
  };
  return LevenbergMarquardt(f, jacobian, x, options);
}

LeastSquaresResult LevenbergMarquardt(const ResidualFunction& f, const JacobianFunction& jacobian,
                                      Eigen::VectorXd* x_io, const LeastSquaresOptions& options) {
  Counted counted{f};
  ResidualFunction residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    return counted(x, r);
  };
  Eigen::VectorXd& x = *x_io;
  const int n = static_cast<int>(x.size());
  const int budget = options.max_evals;
  LeastSquaresResult result;
  Eigen::VectorXd r, r_trial, xs(n);
  const bool per_variable = options.lower.size() == n && options.upper.size() == n;
  const Eigen::VectorXd lower =
      per_variable ? options.lower : Eigen::VectorXd::Constant(n, -options.bound);
  const Eigen::VectorXd upper =
      per_variable ? options.upper : Eigen::VectorXd::Constant(n, options.bound);
  double cost = residuals(x, &r);
  auto finish = [&](int status) {
    result.status = status;
    result.evals = counted.evals;
    result.cost = cost;
    return result;
  };
  if (Failed(cost)) return finish(kNloptFailure);
  double mu = kInitialDamping;
  Eigen::MatrixXd J;
  bool fresh = false;    // J evaluated at x (not updated since)
  bool usable = false;   // J evaluated at x or updated onto it
  int updates_left = 0;  // steps after which J may still be updated instead of evaluated
  while (true) {
    if (!usable) {
      if (counted.evals + n + 1 > budget) break;
      J = jacobian(x, r);
      counted.evals += n;
      fresh = usable = true;
      updates_left = options.broyden_updates;
    }
    const Eigen::VectorXd g = J.transpose() * r;
    const Eigen::MatrixXd H = J.transpose() * J;
    // damped steps until one lowers the cost; an updated J that fails is evaluated instead
    bool accepted = false;
    double trial = cost;
    while (counted.evals < budget) {
      xs = (x + DampedStep(H, g, mu)).cwiseMax(lower).cwiseMin(upper);
      trial = residuals(xs, &r_trial);
      if (trial < cost) {
        accepted = true;
        mu = std::max(mu / kDampingDown, kMinDamping);
        break;
      }
      if (!fresh) break;
      mu *= kDampingUp;
      if (mu > kMaxDamping) break;
    }
    if (!accepted && !fresh && counted.evals < budget) {
      usable = false;
      continue;
    }
    if (!accepted) return finish(mu > kMaxDamping ? kNloptXtolReached : kNloptMaxevalReached);
    const Eigen::VectorXd step = xs - x;
    const double step_norm = step.norm();
    const double decrease = cost - trial;
    if (updates_left > 0 && step_norm > 0) {
      // Broyden's rank-one update: the secant condition J step = r(xs) - r(x)
      J += (r_trial - r - J * step) * (step.transpose() / step.squaredNorm());
      --updates_left;
    } else {
      usable = false;
    }
    fresh = false;
    x = xs;
    r = r_trial;
    cost = trial;
    if (decrease <= options.ftol_rel * cost) return finish(kNloptFtolReached);
    if (step_norm <= options.xtol_rel * (x.norm() + options.xtol_rel))
      return finish(kNloptXtolReached);
  }
  return finish(kNloptMaxevalReached);
}

namespace {

// r(x) for Eigen's LevenbergMarquardt: candidates clamped onto the bounds, the budget enforced
// (a negative return asks it to stop), the best evaluation kept (its x is also where Eigen asks
// for the Jacobian, so its r is reused there).
struct EigenFunctor {
  typedef double Scalar;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  typedef Eigen::VectorXd InputType;
  typedef Eigen::VectorXd ValueType;
  typedef Eigen::MatrixXd JacobianType;

  const ResidualFunction* f;
  const LeastSquaresOptions* options;
  int n = 0, m = 0;
  int evals = 0;
  double best_cost = kFailedEvaluation;
  Eigen::VectorXd best_x, best_r;

  int inputs() const { return n; }
  int values() const { return m; }

  double Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    ++evals;
    Eigen::VectorXd xc = x.cwiseMax(-options->bound).cwiseMin(options->bound);
    double cost = (*f)(xc, r);
    if (cost < best_cost || best_x.size() == 0) {
      best_cost = cost;
      best_x = xc;
      best_r = *r;
    }
    return cost;
  }
  bool Known(const Eigen::VectorXd& x) const { return best_x.size() == x.size() && x == best_x; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) {
    if (Known(x)) {  // the start (evaluated before) or the best point again
      fvec = best_r;
      return 0;
    }
    if (evals >= options->max_evals) return -1;
    Evaluate(x, &fvec);
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& fjac) {
    const bool known = Known(x);
    if (evals + n + (known ? 0 : 1) > options->max_evals) return -1;
    Eigen::VectorXd r;
    if (known) {
      r = best_r;
    } else {
      Evaluate(x, &r);
    }
    ResidualFunction counted = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* rs) {
      ++evals;
      return (*f)(xs, rs);
    };
    fjac = ForwardDifferenceJacobian(counted, x, r, options->fd);
    return 0;
  }
};

int StatusOf(Eigen::LevenbergMarquardtSpace::Status status) {
  using S = Eigen::LevenbergMarquardtSpace::Status;
  switch (status) {
    case S::RelativeReductionTooSmall:
    case S::RelativeErrorAndReductionTooSmall:
    case S::FtolTooSmall:
      return kNloptFtolReached;
    case S::RelativeErrorTooSmall:
    case S::XtolTooSmall:
      return kNloptXtolReached;
    case S::CosinusTooSmall:
    case S::GtolTooSmall:
      return kNloptSuccess;
    case S::TooManyFunctionEvaluation:
    case S::UserAsked:
      return kNloptMaxevalReached;
    default:
      return kNloptFailure;
  }
}

}  // namespace

LeastSquaresResult EigenLevenbergMarquardt(const ResidualFunction& f, Eigen::VectorXd* x,
                                           const LeastSquaresOptions& options) {
  LeastSquaresResult result;
  EigenFunctor functor;
  functor.f = &f;
  functor.options = &options;
  functor.n = static_cast<int>(x->size());
  Eigen::VectorXd r0;
  double cost0 = functor.Evaluate(*x, &r0);
  functor.m = static_cast<int>(r0.size());
  if (Failed(cost0) || functor.n == 0) {
    result.status = Failed(cost0) ? kNloptFailure : kNloptSuccess;
    result.evals = functor.evals;
    result.cost = cost0;
    return result;
  }
  Eigen::LevenbergMarquardt<EigenFunctor> lm(functor);
  lm.parameters.ftol = options.ftol_rel;
  lm.parameters.xtol = options.xtol_rel;
  lm.parameters.maxfev = options.max_evals;
  Eigen::VectorXd xs = *x;
  Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(xs);
  result.status = StatusOf(status);
  result.evals = functor.evals;
  result.cost = functor.best_cost;
  *x = functor.best_x;
  return result;
}

}  // namespace optim
}  // namespace basereact

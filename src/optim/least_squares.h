// Nonlinear least squares, min |r(x)|^2, by Levenberg-Marquardt with a forward-difference
// Jacobian (n + 1 evaluations of r per iteration).
//
// Two implementations behind one interface: LevenbergMarquardt (ours: Marquardt's diagonal
// scaling, the damping divided by 3 on success and multiplied by 4 on failure, steps projected
// onto the bounds) and EigenLevenbergMarquardt (Eigen's unsupported MINPACK port, lmder with our
// Jacobian; no bounds, so its candidates are clamped onto them before evaluation). Both stop
// within `max_evals` evaluations of r, when a step lowers the cost by less than ftol_rel of it,
// or moves x by less than xtol_rel |x|, and report the outcome as an NLopt result code.
#ifndef BASEREACT_OPTIM_LEAST_SQUARES_H_
#define BASEREACT_OPTIM_LEAST_SQUARES_H_

#include <Eigen/Core>
#include <limits>

#include "optim/finite_difference.h"

namespace basereact {
namespace optim {

struct LeastSquaresOptions {
  int max_evals = 100;  // evaluations of r, the start's and the Jacobians' included
  double ftol_rel = 1e-3;
  double xtol_rel = 1e-3;
  double bound = std::numeric_limits<double>::infinity();  // |x_i| <= bound
  FiniteDifference fd;
};

struct LeastSquaresResult {
  int status = -1;  // NLopt result code (optim::NloptStatus)
  int evals = 0;    // evaluations of r
  double cost = 0;  // |r|^2 at the returned x
};

// Ours. \param[in,out] x the start; receives the last accepted point (the best evaluated).
LeastSquaresResult LevenbergMarquardt(const ResidualFunction& f, Eigen::VectorXd* x,
                                      const LeastSquaresOptions& options);

// Eigen's (unsupported/Eigen/NonLinearOptimization). \param[in,out] x as above.
LeastSquaresResult EigenLevenbergMarquardt(const ResidualFunction& f, Eigen::VectorXd* x,
                                           const LeastSquaresOptions& options);

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_LEAST_SQUARES_H_

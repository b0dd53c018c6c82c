// Nonlinear least squares, min |r(x)|^2, by Levenberg-Marquardt with a forward-difference
// Jacobian (n + 1 evaluations of r per iteration; one for an iteration on a Broyden-updated
// Jacobian, LeastSquaresOptions::broyden_updates, ours only).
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
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "optim/finite_difference.h"

namespace basereact {
namespace optim {

struct LeastSquaresOptions {
  int max_evals = 100;  // evaluations of r, the start's and the Jacobians' included
  double ftol_rel = 1e-3;
  double xtol_rel = 1e-3;
  double bound = std::numeric_limits<double>::infinity();  // |x_i| <= bound
  // per-variable bounds lower_i <= x_i <= upper_i instead of bound (ours only; both or neither)
  Eigen::VectorXd lower, upper;
  FiniteDifference fd;
  // Ours only: after an accepted step the Jacobian is updated by Broyden's rank-one formula
  // (the secant condition on the step) instead of evaluated, up to this many steps in a row; a
  // step of an updated Jacobian that does not lower the cost has it evaluated again at the same
  // point. 0: evaluated at every iteration.
  int broyden_updates = 0;
};

// The Jacobian of r at x (r.size() x x.size()), where r = f(x) is known; it counts as x.size()
// evaluations of r against max_evals.
using JacobianFunction =
    std::function<Eigen::MatrixXd(const Eigen::VectorXd& x, const Eigen::VectorXd& r)>;

// The value of a planner's `algorithm` setting that selects LevenbergMarquardt (ours) where the
// setting also takes NLopt's algorithm names.
inline constexpr char kLevenbergMarquardt[] = "LM";

// The choices of such a setting: kLevenbergMarquardt, then NloptAlgorithmNames().
std::vector<std::string> LeastSquaresOrNloptNames();

struct LeastSquaresResult {
  int status = -1;  // NLopt result code (optim::NloptStatus)
  int evals = 0;    // evaluations of r
  double cost = 0;  // |r|^2 at the returned x
};

// Ours. \param[in,out] x the start; receives the last accepted point (the best evaluated).
LeastSquaresResult LevenbergMarquardt(const ResidualFunction& f, Eigen::VectorXd* x,
                                      const LeastSquaresOptions& options);

// Ours with the caller's Jacobian (the forward differences above are this with
// ForwardDifferenceJacobian of f, bit for bit). \param[in,out] x as above.
LeastSquaresResult LevenbergMarquardt(const ResidualFunction& f, const JacobianFunction& jacobian,
                                      Eigen::VectorXd* x, const LeastSquaresOptions& options);

// Eigen's (unsupported/Eigen/NonLinearOptimization). \param[in,out] x as above.
LeastSquaresResult EigenLevenbergMarquardt(const ResidualFunction& f, Eigen::VectorXd* x,
                                           const LeastSquaresOptions& options);

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_LEAST_SQUARES_H_

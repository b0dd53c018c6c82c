// The one finite-difference Jacobian of the optimization layer.
#ifndef BASEREACT_OPTIM_FINITE_DIFFERENCE_H_
#define BASEREACT_OPTIM_FINITE_DIFFERENCE_H_

#include <Eigen/Core>
#include <functional>
#include <limits>

#include "optim/failure.h"

namespace basereact {
namespace optim {

// A vector function of the variables: fills *r at x and returns its cost (for least squares the
// squared norm of r; any objective value otherwise), kFailedEvaluation when it cannot be
// evaluated (r then carries no information). Never throws.
using ResidualFunction = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* r)>;

// The same, told which variable i the point xs differs in from the base point x: *r holds the
// residuals at x on entry, so that f may reuse x's evaluation (e.g. the part of a rollout that
// x_i does not reach). Never throws.
using ColumnResidualFunction =
    std::function<double(const Eigen::VectorXd& xs, int i, Eigen::VectorXd* r)>;

// Forward-difference step h_i = step max(1, |x_i|), taken backward when x_i + h_i would pass
// `upper`.
struct FiniteDifference {
  double step = 1e-6;
  double upper = std::numeric_limits<double>::infinity();
};

// Forward-difference Jacobian dr/dx (r.size() x cols) along the first `cols` variables
// (-1: all) at x, where r = f(x) is already known: one evaluation of f per column. A failed
// neighbour leaves its column zero (no information along that variable).
// \param[in] f the function (called cols times).
// \param[in] x the point (dim n).
// \param[in] r f at x (dim m).
Eigen::MatrixXd ForwardDifferenceJacobian(const ResidualFunction& f, const Eigen::VectorXd& x,
                                          const Eigen::VectorXd& r, const FiniteDifference& fd,
                                          int cols = -1);

// The same with f told the column (ColumnResidualFunction): bit-identical to the above when f
// returns what the plain function would.
Eigen::MatrixXd ForwardDifferenceJacobianByColumn(const ColumnResidualFunction& f,
                                                  const Eigen::VectorXd& x,
                                                  const Eigen::VectorXd& r,
                                                  const FiniteDifference& fd, int cols = -1);

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_FINITE_DIFFERENCE_H_

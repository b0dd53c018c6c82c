#include "optim/finite_difference.h"

#include <algorithm>
#include <cmath>

namespace basereact {
namespace optim {

Eigen::MatrixXd ForwardDifferenceJacobianByColumn(const ColumnResidualFunction& f,
                                                  const Eigen::VectorXd& x,
                                                  const Eigen::VectorXd& r,
                                                  const FiniteDifference& fd, int cols) {
  if (cols < 0) cols = static_cast<int>(x.size());
  Eigen::MatrixXd J(r.size(), cols);
  Eigen::VectorXd r_step, xs = x;
  for (int i = 0; i < cols; ++i) {
    double h = fd.step * std::max(1.0, std::abs(x(i)));
    if (x(i) + h > fd.upper) h = -h;
    xs(i) = x(i) + h;
    r_step = r;
    double value = f(xs, i, &r_step);
    xs(i) = x(i);
    J.col(i) = Failed(value) ? Eigen::VectorXd::Zero(r.size()) : Eigen::VectorXd((r_step - r) / h);
  }
  return J;
}

Eigen::MatrixXd ForwardDifferenceJacobian(const ResidualFunction& f, const Eigen::VectorXd& x,
                                          const Eigen::VectorXd& r, const FiniteDifference& fd,
                                          int cols) {
  return ForwardDifferenceJacobianByColumn(
      [&f](const Eigen::VectorXd& xs, int, Eigen::VectorXd* rs) { return f(xs, rs); }, x, r, fd,
      cols);
}

}  // namespace optim
}  // namespace basereact

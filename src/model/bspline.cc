#include "model/bspline.h"

#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace basereact {

using Spline1 = Eigen::Spline<double, 1>;

UniformBSpline::UniformBSpline(double duration, int intervals, int degree)
    : duration_(duration), intervals_(intervals), degree_(degree) {
  if (!(duration > 0) || intervals < 1 || degree < 1 || degree > 5)
    throw std::invalid_argument("UniformBSpline: needs duration > 0, intervals >= 1, degree 1..5");
  // clamped knots on u in [0, 1]
  knots_.resize(intervals + 2 * degree + 1);
  for (int i = 0; i < knots_.size(); ++i) {
    int k = std::clamp(i - degree, 0, intervals);
    knots_(i) = static_cast<double>(k) / intervals;
  }
}

Eigen::VectorXd UniformBSpline::Basis(double t, int order) const {
  if (order < 0 || order > degree_)
    throw std::invalid_argument("UniformBSpline::Basis: order must be in [0, degree]");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size());
  // outside [0, T]: the end value, no motion
  if (t < 0 || t > duration_) {
    if (order == 0) out(t < 0 ? 0 : size() - 1) = 1;
    return out;
  }
  // on [0, T] (the ends included, one-sided there); T itself belongs to the last interval
  const double u = std::min(t / duration_, 1.0);
  const Eigen::DenseIndex span = Spline1::Span(u, degree_, knots_);
  // derivatives with respect to u: row r holds the r-th derivative of the p + 1 functions
  // non-zero at u, N_{span-p} .. N_span
  Spline1::BasisDerivativeType d = Spline1::BasisFunctionDerivatives(u, order, degree_, knots_);
  const double scale = std::pow(duration_, -order);
  for (int j = 0; j <= degree_; ++j) out(span - degree_ + j) = scale * d(order, j);
  return out;
}

}  // namespace basereact

// Uniform clamped B-splines on [0, T]: the admissible functions of the global planner.
//
// S equal intervals of length h = T / S and degree p give S + p basis functions N_i(t) (knots
// 0 repeated p + 1 times, k h for k = 1..S-1, T repeated p + 1 times), so a spline
//   y(t) = sum_i c_i N_i(t),   i = 0..S+p-1,
// interpolates its end coefficients (y(0) = c_0, y(T) = c_last) and its first r derivatives at
// 0 depend only on c_0..c_r (likewise at T): fixing the first and last r + 1 coefficients fixes
// the boundary state. Every N_i is non-zero on at most p + 1 intervals, so a coefficient shapes
// the motion locally. Evaluation uses Eigen's Splines module; outside [0, T] the spline is
// extended by its end values and its derivatives are zero. Units: t in s, derivatives per s^r.
#ifndef BASEREACT_MODEL_BSPLINE_H_
#define BASEREACT_MODEL_BSPLINE_H_

#include <Eigen/Core>

namespace basereact {

class UniformBSpline {
 public:
  // Basis of `intervals` (S >= 1) intervals of degree `degree` (1..5) on [0, duration].
  UniformBSpline(double duration, int intervals, int degree);

  int size() const { return intervals_ + degree_; }  // number of basis functions
  int degree() const { return degree_; }
  int intervals() const { return intervals_; }
  double duration() const { return duration_; }

  // Values of all basis functions (size()) at t, or of their `order`-th derivative
  // (0 <= order <= degree, else std::invalid_argument; 1/s^order). At 0 and T the one-sided
  // derivatives from inside; outside [0, T] the end values and zero derivatives.
  Eigen::VectorXd Basis(double t, int order = 0) const;

 private:
  double duration_;
  int intervals_, degree_;
  Eigen::Array<double, 1, Eigen::Dynamic> knots_;  // on the normalized u = t / T
};

}  // namespace basereact

#endif  // BASEREACT_MODEL_BSPLINE_H_

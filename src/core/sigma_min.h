/// \file
/// The smallest singular value of a task matrix, cheaply, for matrices that change little from
/// call to call (a task matrix tick by tick).
///
/// SigmaMinTracker runs a one-sided (Hestenes) Jacobi iteration on W = A V, V the previous call's
/// right singular vectors: W's columns are then nearly orthogonal and one or two sweeps
/// re-orthogonalize them (a cold Jacobi SVD of a 6 x 6 matrix takes six or more). Its result
/// differs from Eigen's JacobiSVD (MinSingularValue) by rounding only: both are backward stable,
/// so the difference is a few hundred eps ||A|| at most (tests/sigma_min_test.cc).
///
/// ExactMinimum gives the smallest MinSingularValue over a sequence of matrices bit for bit, but
/// runs the JacobiSVD only on the few matrices whose tracked value is within 1e-12 ||A||_F of the
/// smallest one: the others cannot hold the minimum.
#ifndef BASEREACT_CORE_SIGMA_MIN_H_
#define BASEREACT_CORE_SIGMA_MIN_H_

#include <Eigen/Core>
#include <limits>
#include <utility>
#include <vector>

namespace basereact {

/// sigma_min of a sequence of matrices, warm-started from the previous call.
class SigmaMinTracker {
 public:
  /// Largest dimension handled without heap allocation; larger matrices use MinSingularValue.
  static constexpr int kMaxDim = 8;

  /// Forgets the warm start (the next call starts from V = I).
  void Reset() { calls_ = 0; }

  /// Smallest singular value of A (0 for an empty matrix, NaN for a non-finite entry, as
  /// MinSingularValue).
  /// \param[in] A  any matrix (rows x cols)
  /// \return sigma_min (A's units), within a few hundred eps ||A||_2 of JacobiSVD's
  double Compute(const Eigen::MatrixXd& A);

 private:
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
  // one-sided Jacobi sweeps on w_ (columns rotated in place, the rotations accumulated in v_);
  // false when they did not converge
  bool Sweeps(int max_sweeps);

  Small v_, w_;
  bool tall_ = true;  // w_ = A v_ (A has at least as many rows as columns), else A^T v_
  int calls_ = 0;     // since the last cold start
};

/// The smallest MinSingularValue (JacobiSVD) over a sequence of matrices, exactly, with few SVDs.
class ExactMinimum {
 public:
  /// Starts a new sequence.
  void Reset();
  /// Adds a matrix of the sequence.
  /// \param[in] A  any matrix (rows x cols)
  void Push(const Eigen::MatrixXd& A);
  /// min over the pushed matrices of MinSingularValue(A), NaNs ignored (as std::min(min, value)
  /// in push order would), +infinity when none was pushed.
  /// \return sigma_min (A's units)
  double Minimum() const;

 private:
  SigmaMinTracker tracker_;
  double best_upper_ = std::numeric_limits<double>::infinity();  // smallest upper bound so far
  std::vector<std::pair<double, Eigen::MatrixXd>> kept_;  // (lower bound, A) that may hold it
};

}  // namespace basereact

#endif  // BASEREACT_CORE_SIGMA_MIN_H_

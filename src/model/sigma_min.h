/// \file
/// The smallest singular value of a task matrix, cheaply, for matrices that change little from
/// call to call (a task matrix tick by tick).
///
/// SigmaMinTracker first tries a certified inverse iteration. W is A or A^T, whichever is tall;
/// x, the previous call's right singular vector of sigma_min, is refined by one step of shifted
/// inverse iteration on W^T W (one LU of W^T W - theta I, theta x's Rayleigh quotient), and the
/// result is accepted only when Kato-Temple's bound proves |W x| within 2e-15 ||A||_F of
/// sigma_min. The bound needs a lower bound mu on the second-smallest singular value; Weyl's
/// inequality gives one from the last Jacobi call: mu = sigma_2(A_ref) - ||A - A_ref||_F. Where
/// the bound does not hold (no reference yet, A far from A_ref, a nearly double sigma_min) it
/// runs a one-sided (Hestenes) Jacobi iteration on W V, V the last Jacobi call's right singular
/// vectors (one or two sweeps from the warm start; a cold Jacobi SVD of a 6 x 6 matrix takes six
/// or more), which refreshes the reference. The certified path costs about a quarter of a warm
/// Jacobi call on a task matrix tick by tick. Either result differs from Eigen's JacobiSVD
/// (MinSingularValue) by rounding only: all are backward stable, so the difference is a few
/// hundred eps ||A|| at most (tests/model/sigma_min_test.cc).
///
/// ExactMinimum gives the smallest MinSingularValue over a sequence of matrices bit for bit, but
/// runs the JacobiSVD only on the few matrices whose tracked value is within 1e-12 ||A||_F of the
/// smallest one: the others cannot hold the minimum.
#ifndef BASEREACT_MODEL_SIGMA_MIN_H_
#define BASEREACT_MODEL_SIGMA_MIN_H_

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

  /// Forgets the warm start (the next call runs the Jacobi iteration from V = I).
  void Reset() {
    calls_ = 0;
    has_ref_ = false;
  }

  /// Smallest singular value of A (0 for an empty matrix, NaN for a non-finite entry, as
  /// MinSingularValue).
  /// \param[in] A  any matrix (rows x cols)
  /// \return sigma_min (A's units), within a few hundred eps ||A||_2 of JacobiSVD's
  double Compute(const Eigen::MatrixXd& A);

  /// Calls answered by the certified inverse iteration since construction (the rest ran the
  /// Jacobi iteration or MinSingularValue).
  long certified_calls() const { return certified_calls_; }

 private:
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;
  // sigma_min of the tall-oriented w by inverse iteration from x_, into *sigma; false when
  // Kato-Temple's bound does not prove it (nothing changed then)
  bool Certified(const Small& w, double* sigma);
  // sigma_min of the tall-oriented w by Jacobi sweeps from v_; refreshes the reference
  double Jacobi(const Small& w, bool tall, const Eigen::MatrixXd& A);
  // one-sided Jacobi sweeps on w_ (columns rotated in place, the rotations accumulated in v_);
  // false when they did not converge
  bool Sweeps(int max_sweeps);

  Small v_, w_;
  bool tall_ = true;  // w_ = A v_ (A has at least as many rows as columns), else A^T v_
  int calls_ = 0;     // Jacobi calls since the last cold start
  // the reference for the certified path: the last Jacobi call's tall-oriented matrix, a lower
  // bound on its second-smallest singular value, and the right singular vector of sigma_min
  Small w_ref_;
  double sigma2_ref_ = 0;
  SmallVector x_;
  bool has_ref_ = false;
  long certified_calls_ = 0;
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

#endif  // BASEREACT_MODEL_SIGMA_MIN_H_

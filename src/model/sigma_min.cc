#include "model/sigma_min.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/rollout.h"

namespace basereact {

namespace {

// A pair of columns counts as orthogonal when |w_p . w_q| <= kTol |w_p| |w_q| (~10 eps).
constexpr double kTol = 2e-15;
// A cold start (V = I) every kRefresh calls keeps V orthonormal: the rotations accumulated in it
// lose orthogonality by ~eps each.
constexpr int kRefresh = 32;
// Sweeps before falling back to JacobiSVD (a cold 8 x 8 converges in ~8).
constexpr int kMaxSweeps = 30;
// The certified path's result is within this times ||A||_F of sigma_min (~10-20 eps ||A||_2 on
// the task shapes, the Jacobi path's own rounding), and needs at most this many shifted inverse
// iterations from the previous call's vector (one, nearly always, on a task matrix tick by tick)
// before it falls back to the Jacobi path.
constexpr double kCertifiedTol = 2e-15;
constexpr int kMaxInverseIterations = 3;
// The Jacobi path's sigma_2 is lowered by this times ||A||_F (its rounding) for Weyl's bound.
constexpr double kReferenceMargin = 1e-13;

// The LU factors (partial pivoting, in place, column-major k x k with leading dimension kMaxDim)
// of W^T W - shift I, W column-major m x k; false at an exactly zero pivot.
bool ShiftedGramLu(const double* w, int m, int k, double shift, double* lu, int* pivot) {
  constexpr int ld = SigmaMinTracker::kMaxDim;
  for (int j = 0; j < k; ++j) {
    for (int i = j; i < k; ++i) {
      double g = 0;
      for (int r = 0; r < m; ++r) g += w[r + i * m] * w[r + j * m];
      lu[i + j * ld] = g;
      lu[j + i * ld] = g;
    }
    lu[j + j * ld] -= shift;
  }
  for (int j = 0; j < k; ++j) {
    int p = j;
    for (int i = j + 1; i < k; ++i) {
      if (std::abs(lu[i + j * ld]) > std::abs(lu[p + j * ld])) p = i;
    }
    pivot[j] = p;
    if (lu[p + j * ld] == 0) return false;
    if (p != j) {
      for (int c = 0; c < k; ++c) std::swap(lu[j + c * ld], lu[p + c * ld]);
    }
    for (int i = j + 1; i < k; ++i) {
      const double l = lu[i + j * ld] / lu[j + j * ld];
      lu[i + j * ld] = l;
      for (int c = j + 1; c < k; ++c) lu[i + c * ld] -= l * lu[j + c * ld];
    }
  }
  return true;
}

// x <- (W^T W - shift I)^-1 x from ShiftedGramLu's factors, normalized; false when the result is
// not finite.
bool ShiftedInverseStep(const double* lu, const int* pivot, int k, double* x) {
  constexpr int ld = SigmaMinTracker::kMaxDim;
  for (int j = 0; j < k; ++j) std::swap(x[j], x[pivot[j]]);
  for (int i = 0; i < k; ++i) {  // L z = P x (unit diagonal)
    for (int p = 0; p < i; ++p) x[i] -= lu[i + p * ld] * x[p];
  }
  for (int i = k - 1; i >= 0; --i) {  // U x = z
    double v = x[i];
    for (int p = i + 1; p < k; ++p) v -= lu[i + p * ld] * x[p];
    x[i] = v / lu[i + i * ld];
  }
  double norm = 0;
  for (int i = 0; i < k; ++i) norm += x[i] * x[i];
  norm = std::sqrt(norm);
  if (!(norm > 0 && std::isfinite(norm))) return false;
  for (int i = 0; i < k; ++i) x[i] /= norm;
  return true;
}

// The Rayleigh quotient theta = |W x|^2 of W^T W at the unit vector x, the squared norm of its
// residual W^T W x - theta x into *residual2, and |W x| into *norm.
double Rayleigh(const double* w, int m, int k, const double* x, double* residual2, double* norm) {
  double y[SigmaMinTracker::kMaxDim];
  double theta = 0;
  for (int r = 0; r < m; ++r) {
    double v = 0;
    for (int j = 0; j < k; ++j) v += w[r + j * m] * x[j];
    y[r] = v;
    theta += v * v;
  }
  double res = 0;
  for (int j = 0; j < k; ++j) {
    double v = -theta * x[j];
    for (int r = 0; r < m; ++r) v += w[r + j * m] * y[r];
    res += v * v;
  }
  *residual2 = res;
  *norm = std::sqrt(theta);
  return theta;
}

}  // namespace

bool SigmaMinTracker::Sweeps(int max_sweeps) {
  const int m = static_cast<int>(w_.rows()), k = static_cast<int>(w_.cols());
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p + 1 < k; ++p) {
      for (int q = p + 1; q < k; ++q) {
        const double a = w_.col(p).squaredNorm(), b = w_.col(q).squaredNorm();
        const double g = w_.col(p).dot(w_.col(q));
        if (!(std::abs(g) > kTol * std::sqrt(a * b))) continue;
        rotated = true;
        // the rotation that makes columns p and q orthogonal (the smaller angle)
        const double zeta = (b - a) / (2 * g);
        const double t = std::abs(zeta) > 1e150 ? 0.5 / zeta
                                                : std::copysign(1.0, zeta) /
                                                      (std::abs(zeta) + std::sqrt(1 + zeta * zeta));
        const double c = 1 / std::sqrt(1 + t * t), s = c * t;
        for (int i = 0; i < m; ++i) {
          const double x = w_(i, p), y = w_(i, q);
          w_(i, p) = c * x - s * y;
          w_(i, q) = s * x + c * y;
        }
        for (int i = 0; i < k; ++i) {
          const double x = v_(i, p), y = v_(i, q);
          v_(i, p) = c * x - s * y;
          v_(i, q) = s * x + c * y;
        }
      }
    }
    if (!rotated) return true;
  }
  return false;
}

double SigmaMinTracker::Compute(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0;
  if (!A.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const bool tall = A.rows() >= A.cols();
  const int m = static_cast<int>(tall ? A.rows() : A.cols());
  if (m > kMaxDim) return MinSingularValue(A);
  Small w;
  if (tall) {
    w = A;
  } else {
    w = A.transpose();
  }
  double sigma;
  if (has_ref_ && tall == tall_ && w.rows() == w_ref_.rows() && w.cols() == w_ref_.cols() &&
      Certified(w, &sigma)) {
    ++certified_calls_;
    return sigma;
  }
  return Jacobi(w, tall, A);
}

bool SigmaMinTracker::Certified(const Small& w, double* sigma) {
  // Weyl: |sigma_i(W) - sigma_i(W_ref)| <= ||W - W_ref||_2 <= ||W - W_ref||_F
  const double mu = sigma2_ref_ - (w - w_ref_).norm();
  if (!(mu > 0)) return false;
  const int m = static_cast<int>(w.rows()), k = static_cast<int>(w.cols());
  const double bound = kCertifiedTol * w.norm();
  double x[kMaxDim];
  for (int j = 0; j < k; ++j) x[j] = x_(j);
  double lu[kMaxDim * kMaxDim];
  int pivot[kMaxDim];
  for (int iteration = 0; iteration <= kMaxInverseIterations; ++iteration) {
    // shifted inverse iteration, the shift the warm vector's Rayleigh quotient (within
    // delta^2 of sigma_min^2 for a vector delta off, so each step takes delta to ~delta^3)
    if (iteration > 0 && !ShiftedInverseStep(lu, pivot, k, x)) return false;
    double residual2, norm;
    const double theta = Rayleigh(w.data(), m, k, x, &residual2, &norm);
    // Kato-Temple: when (-inf, mu^2) holds one eigenvalue of W^T W (sigma_min^2 <= theta < mu^2),
    // sigma_min^2 >= theta - |r|^2 / (mu^2 - theta); and sigma_min^2 <= theta
    const double gap = mu * mu - theta;
    if (!(gap > 0)) return false;
    const double lower = theta - residual2 / gap;
    if (lower > 0 && norm - std::sqrt(lower) <= bound) {
      for (int j = 0; j < k; ++j) x_(j) = x[j];
      *sigma = norm;
      return true;
    }
    if (iteration == 0 && !ShiftedGramLu(w.data(), m, k, theta, lu, pivot)) return false;
  }
  return false;
}

double SigmaMinTracker::Jacobi(const Small& w, bool tall, const Eigen::MatrixXd& A) {
  // warm start from the previous V when the shape is the same
  const int m = static_cast<int>(w.rows()), k = static_cast<int>(w.cols());
  const bool warm =
      calls_ > 0 && calls_ < kRefresh && tall == tall_ && v_.rows() == k && w_.rows() == m;
  if (!warm) {
    v_.setIdentity(k, k);
    calls_ = 0;
  }
  tall_ = tall;
  ++calls_;
  w_.noalias() = w * v_;
  has_ref_ = false;
  if (!Sweeps(kMaxSweeps)) {
    calls_ = 0;
    return MinSingularValue(A);
  }
  // W V has orthogonal columns: their norms are the singular values
  int smallest = 0;
  double sigma = std::numeric_limits<double>::infinity();
  double second = std::numeric_limits<double>::infinity();
  for (int j = 0; j < k; ++j) {
    const double s = w_.col(j).norm();
    if (s < sigma) {
      second = sigma;
      sigma = s;
      smallest = j;
    } else {
      second = std::min(second, s);
    }
  }
  if (k >= 2) {
    // the reference for the certified path; sigma_2 lowered by its own rounding (Jacobi's
    // backward error, a few hundred eps ||W|| at most)
    w_ref_ = w;
    sigma2_ref_ = second - kReferenceMargin * w.norm();
    x_ = v_.col(smallest).normalized();
    has_ref_ = true;
  }
  return sigma;
}

void ExactMinimum::Reset() {
  tracker_.Reset();
  kept_.clear();
  best_upper_ = std::numeric_limits<double>::infinity();
}

void ExactMinimum::Push(const Eigen::MatrixXd& A) {
  const double estimate = tracker_.Compute(A);
  // a non-finite A: MinSingularValue is NaN there, which the minimum ignores
  if (std::isnan(estimate)) return;
  // the tracker and JacobiSVD are both within a few hundred eps ||A||_2 of the true value; the
  // bracket is 1e-12 ||A||_F (>= 4500 eps ||A||_2) wide on either side
  const double margin = 1e-12 * A.norm();
  const double lower = estimate - margin, upper = estimate + margin;
  if (upper < best_upper_) {
    best_upper_ = upper;
    kept_.erase(std::remove_if(kept_.begin(), kept_.end(),
                               [&](const auto& c) { return c.first > best_upper_; }),
                kept_.end());
  }
  if (lower <= best_upper_) kept_.emplace_back(lower, A);
}

double ExactMinimum::Minimum() const {
  double out = std::numeric_limits<double>::infinity();
  for (const auto& [lower, A] : kept_) {
    if (lower <= best_upper_) out = std::min(out, MinSingularValue(A));
  }
  return out;
}

}  // namespace basereact

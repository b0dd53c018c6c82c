#include "core/sigma_min.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rollout.h"

namespace basereact {

namespace {

// A pair of columns counts as orthogonal when |w_p . w_q| <= kTol |w_p| |w_q| (~10 eps).
constexpr double kTol = 2e-15;
// A cold start (V = I) every kRefresh calls keeps V orthonormal: the rotations accumulated in it
// lose orthogonality by ~eps each.
constexpr int kRefresh = 32;
// Sweeps before falling back to JacobiSVD (a cold 8 x 8 converges in ~8).
constexpr int kMaxSweeps = 30;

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
  const int k = static_cast<int>(tall ? A.cols() : A.rows());
  if (m > kMaxDim) return MinSingularValue(A);
  // warm start from the previous V when the shape is the same
  const bool warm =
      calls_ > 0 && calls_ < kRefresh && tall == tall_ && v_.rows() == k && w_.rows() == m;
  if (!warm) {
    v_.setIdentity(k, k);
    calls_ = 0;
  }
  tall_ = tall;
  ++calls_;
  if (tall) {
    w_.noalias() = A * v_;
  } else {
    w_.noalias() = A.transpose() * v_;
  }
  if (!Sweeps(kMaxSweeps)) {
    calls_ = 0;
    return MinSingularValue(A);
  }
  // W = A V has orthogonal columns: their norms are the singular values
  double sigma = std::numeric_limits<double>::infinity();
  for (int j = 0; j < k; ++j) sigma = std::min(sigma, w_.col(j).norm());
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

// SigmaMinTracker against Eigen's JacobiSVD (MinSingularValue), ExactMinimum against the
// brute-force minimum, on random matrices of the task matrices' shapes.
#include "model/sigma_min.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "model/rollout.h"

namespace basereact {
namespace {

// Largest singular value (the tolerances below are relative to it).
double SigmaMax(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
}

// A random rows x cols matrix; every third one has its smallest singular value scaled down by
// 1e-6 (near-singular, as a task matrix near a singularity).
Eigen::MatrixXd RandomMatrix(std::mt19937* gen, int rows, int cols, int i) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(rows, cols);
  for (Eigen::Index k = 0; k < A.size(); ++k) A(k) = normal(*gen);
  if (i % 3 == 1) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(rows, cols);
    const Eigen::Index p = svd.singularValues().size();
    for (Eigen::Index k = 0; k < p; ++k) S(k, k) = svd.singularValues()(k);
    S(p - 1, p - 1) *= 1e-6;
    A = svd.matrixU() * S * svd.matrixV().transpose();
  }
  return A;
}

// Both methods are backward stable: sigma_min is within c eps sigma_max of the true value. The
// bound asserted is 1e-13 sigma_max (~450 eps); measured at most ~5e-16 sigma_max (2-3 eps).
constexpr double kTolerance = 1e-13;

TEST(SigmaMinTest, ColdMatchesJacobiSvdOnRandomMatrices) {
  std::mt19937 gen(7);
  const int shapes[][2] = {{2, 2}, {3, 3}, {6, 6}, {6, 7}, {3, 5}, {2, 4}, {7, 6}, {8, 8}};
  for (const auto& shape : shapes) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::MatrixXd A = RandomMatrix(&gen, shape[0], shape[1], i);
      SigmaMinTracker tracker;  // a fresh one: the cold start
      EXPECT_NEAR(tracker.Compute(A), MinSingularValue(A), kTolerance * SigmaMax(A))
          << shape[0] << " x " << shape[1] << " #" << i;
    }
  }
}

TEST(SigmaMinTest, WarmStartMatchesJacobiSvdAlongASequence) {
  // a slowly changing matrix, as a task matrix tick by tick: A(t) = A0 + t A1 (through a
  // near-singular point of the path no earlier than it happens)
  std::mt19937 gen(11);
  for (int shape : {3, 6}) {
    const Eigen::MatrixXd A0 = RandomMatrix(&gen, shape, shape, 0);
    const Eigen::MatrixXd A1 = RandomMatrix(&gen, shape, shape, 0);
    SigmaMinTracker tracker;
    for (int k = 0; k < 500; ++k) {
      const Eigen::MatrixXd A = A0 + 1e-3 * k * A1;
      EXPECT_NEAR(tracker.Compute(A), MinSingularValue(A), kTolerance * SigmaMax(A)) << k;
    }
    // most calls took the certified inverse iteration (measured 480+ of 500), not the Jacobi one
    EXPECT_GT(tracker.certified_calls(), 400) << shape;
  }
}

// U diag(s) V^T with U and V turning slowly and the two smallest singular values crossing:
// s_1 = 0.4 + t, s_2 = 0.9 - t (they cross at t = 0.25), the others 2, 3, ...
Eigen::MatrixXd Crossing(int rows, int cols, double t, const Eigen::MatrixXd& X,
                         const Eigen::MatrixXd& Y) {
  const Eigen::MatrixXd U = (t * X).exp(), V = (t * Y).exp();  // X, Y skew: U, V orthogonal
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(rows, cols);
  const int p = std::min(rows, cols);
  for (int k = 0; k < p; ++k) S(k, k) = k == 0 ? 0.4 + t : k == 1 ? 0.9 - t : 1.0 + k;
  return U * S * V.transpose();
}

TEST(SigmaMinTest, FollowsTheSmallestThroughACrossing) {
  // inverse iteration follows the vector it starts from: past a crossing that vector belongs to
  // the second-smallest value, so only Weyl's bound (mu shrinks as A moves away from the
  // reference) sends it back to the Jacobi path in time; without it this test fails by ~0.1
  std::mt19937 gen(13);
  const int shapes[][2] = {{3, 3}, {6, 6}, {6, 7}, {7, 6}};
  for (const auto& shape : shapes) {
    auto skew = [&](int n) {
      const Eigen::MatrixXd R = RandomMatrix(&gen, n, n, 0);
      return Eigen::MatrixXd(R - R.transpose());
    };
    const Eigen::MatrixXd X = skew(shape[0]), Y = skew(shape[1]);
    SigmaMinTracker tracker;
    for (int k = 0; k <= 1000; ++k) {
      const Eigen::MatrixXd A = Crossing(shape[0], shape[1], 5e-4 * k, X, Y);
      EXPECT_NEAR(tracker.Compute(A), MinSingularValue(A), kTolerance * SigmaMax(A))
          << shape[0] << " x " << shape[1] << " step " << k;
    }
    EXPECT_GT(tracker.certified_calls(), 500) << shape[0] << " x " << shape[1];
  }
}

TEST(SigmaMinTest, EdgeCasesAsMinSingularValue) {
  SigmaMinTracker tracker;
  EXPECT_EQ(tracker.Compute(Eigen::MatrixXd(0, 0)), 0);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  A(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(tracker.Compute(A)));
  EXPECT_DOUBLE_EQ(tracker.Compute(Eigen::MatrixXd::Identity(3, 7)), 1);
  EXPECT_EQ(tracker.Compute(Eigen::MatrixXd::Zero(3, 3)), 0);
  // larger than kMaxDim: MinSingularValue itself
  std::mt19937 gen(3);
  const Eigen::MatrixXd big = RandomMatrix(&gen, 9, 9, 0);
  EXPECT_EQ(tracker.Compute(big), MinSingularValue(big));
}

TEST(SigmaMinTest, ExactMinimumIsTheBruteForceMinimumBitForBit) {
  std::mt19937 gen(5);
  for (int shape : {2, 3, 6}) {
    for (int trial = 0; trial < 20; ++trial) {
      // a sequence that dips toward a near-singular matrix and back, plus a non-finite one
      const Eigen::MatrixXd A0 = RandomMatrix(&gen, shape, shape, 1);
      const Eigen::MatrixXd A1 = RandomMatrix(&gen, shape, shape, 0);
      ExactMinimum exact;
      exact.Reset();
      double brute = std::numeric_limits<double>::infinity();
      for (int k = -100; k <= 100; ++k) {
        Eigen::MatrixXd A = A0 + 1e-4 * (k + 0.3 * trial) * A1;
        if (k == 50) A(0, 0) = std::numeric_limits<double>::quiet_NaN();
        exact.Push(A);
        brute = std::min(brute, MinSingularValue(A));
      }
      const double got = exact.Minimum();
      EXPECT_EQ(std::memcmp(&got, &brute, sizeof(double)), 0)
          << got << " vs " << brute << " (" << shape << ", trial " << trial << ")";
    }
  }
  ExactMinimum none;
  none.Reset();
  EXPECT_EQ(none.Minimum(), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace basereact

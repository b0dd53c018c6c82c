#include "model/redundancy.h"

#include <Eigen/LU>

#include <algorithm>

#include "model/rollout.h"

namespace basereact {

Eigen::MatrixXd Columns(const Eigen::MatrixXd& A, const std::vector<int>& cols) {
  Eigen::MatrixXd out;
  CopyColumns(A, cols, &out);
  return out;
}

Partition PartitionWithRedundant(const Eigen::MatrixXd& A, const std::vector<int>& free,
                                 const std::vector<int>& redundant) {
  Partition p;
  p.redundant = redundant;
  for (int j : free) {
    if (std::find(redundant.begin(), redundant.end(), j) == redundant.end()) {
      p.nonredundant.push_back(j);
    }
  }
  p.sigma_min = MinSingularValue(Columns(A, p.nonredundant));
  return p;
}

std::vector<std::vector<int>> Subsets(const std::vector<int>& items, int r) {
  std::vector<std::vector<int>> out;
  std::vector<bool> pick(items.size(), false);
  std::fill(pick.begin(), pick.begin() + r, true);
  do {
    std::vector<int> subset;
    for (size_t i = 0; i < items.size(); ++i) {
      if (pick[i]) subset.push_back(items[i]);
    }
    out.push_back(subset);
  } while (std::prev_permutation(pick.begin(), pick.end()));
  return out;
}

Partition BestPartition(const Eigen::MatrixXd& A, const std::vector<int>& free) {
  // every redundant subset (at most C(7, 1) or C(5, 2) here)
  const int r = static_cast<int>(free.size()) - static_cast<int>(A.rows());
  Partition best;
  best.sigma_min = -1;
  for (const std::vector<int>& redundant : Subsets(free, r)) {
    Partition p = PartitionWithRedundant(A, free, redundant);
    if (p.sigma_min > best.sigma_min) best = p;
  }
  return best;
}

Eigen::VectorXd PartitionedAccelerations(const Partition& partition, const Eigen::MatrixXd& A,
                                         const Eigen::VectorXd& h, const Eigen::VectorXd& xdd,
                                         const Eigen::VectorXd& qdd_r) {
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(A.cols());
  Eigen::VectorXd rhs = xdd - h;
  for (size_t j = 0; j < partition.redundant.size(); ++j) {
    qdd(partition.redundant[j]) = qdd_r(j);
    rhs -= A.col(partition.redundant[j]) * qdd_r(j);
  }
  Eigen::VectorXd qdd_n = Columns(A, partition.nonredundant).partialPivLu().solve(rhs);
  for (size_t j = 0; j < partition.nonredundant.size(); ++j) {
    qdd(partition.nonredundant[j]) = qdd_n(j);
  }
  return qdd;
}

std::vector<int> OneBased(const std::vector<int>& joints) {
  std::vector<int> out;
  for (int j : joints) out.push_back(j + 1);
  return out;
}

}  // namespace basereact

#include "core/redundancy.h"

#include <algorithm>

#include "core/rollout.h"

namespace basereact {

Eigen::MatrixXd Columns(const Eigen::MatrixXd& A, const std::vector<int>& cols) {
  Eigen::MatrixXd out(A.rows(), cols.size());
  for (size_t c = 0; c < cols.size(); ++c) out.col(c) = A.col(cols[c]);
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

Partition BestPartition(const Eigen::MatrixXd& A, const std::vector<int>& free) {
  // enumerate the redundant subsets (at most C(7, 1) or C(5, 2) here)
  const int r = static_cast<int>(free.size()) - static_cast<int>(A.rows());
  Partition best;
  best.sigma_min = -1;
  std::vector<bool> pick(free.size(), false);
  std::fill(pick.begin(), pick.begin() + r, true);
  do {
    std::vector<int> redundant;
    for (size_t i = 0; i < free.size(); ++i) {
      if (pick[i]) redundant.push_back(free[i]);
    }
    Partition p = PartitionWithRedundant(A, free, redundant);
    if (p.sigma_min > best.sigma_min) best = p;
  } while (std::prev_permutation(pick.begin(), pick.end()));
  return best;
}

}  // namespace basereact

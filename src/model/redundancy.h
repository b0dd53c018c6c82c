/// \file
/// Partition of the free arm joints into non-redundant and redundant ones (paper eq. 11):
/// A qdd = [A_n A_r] [qdd_n; qdd_r], with A_n square (task rows x task rows) and invertible, so
/// qdd_n = A_n^-1 (xdd - h - A_r qdd_r) (eqs. 13-14 at the acceleration level).
#ifndef BASEREACT_MODEL_REDUNDANCY_H_
#define BASEREACT_MODEL_REDUNDANCY_H_

#include <Eigen/Core>
#include <vector>

namespace basereact {

/// Free arm joints split into non-redundant ones (solving the task) and redundant ones.
struct Partition {
  std::vector<int> nonredundant;  ///< arm joint indices (0-based), |rows| of them
  std::vector<int> redundant;     ///< the other free joints
  double sigma_min = 0;           ///< smallest singular value of A_n
};

/// Every size-r subset of `items`, in lexicographic order (candidate redundant sets).
/// \param[in] items  the items (e.g. 0-based free joint indices)
/// \param[in] r  the subset size, 0 <= r <= items.size()
/// \return every subset (C(items.size(), r) of them, each of dim r), items kept in their order
std::vector<std::vector<int>> Subsets(const std::vector<int>& items, int r);

/// The partition of `free` whose A_n (columns of the task matrix A, rows x n) has the largest
/// smallest singular value. Requires |free| >= rows.
/// \param[in] A  the task matrix (rows x n; m/rad or rad/rad)
/// \param[in] free  0-based indices of the free arm joints (dim >= rows)
/// \return the partition (|redundant| = |free| - rows), with its sigma_min
Partition BestPartition(const Eigen::MatrixXd& A, const std::vector<int>& free);

/// The partition with the given redundant joints (a subset of `free`), scored on A.
/// \param[in] A  the task matrix (rows x n; m/rad or rad/rad)
/// \param[in] free  0-based indices of the free arm joints
/// \param[in] redundant  0-based indices of the redundant joints, a subset of `free`
/// \return the partition: the other free joints non-redundant, sigma_min of their A_n
Partition PartitionWithRedundant(const Eigen::MatrixXd& A, const std::vector<int>& free,
                                 const std::vector<int>& redundant);

/// Columns `cols` of A.
/// \param[in] A  a matrix (rows x n)
/// \param[in] cols  0-based column indices (dim k)
/// \return the columns, in the order of `cols` (rows x k)
Eigen::MatrixXd Columns(const Eigen::MatrixXd& A, const std::vector<int>& cols);

/// The same into `dst`'s storage (no allocation once it has the size: for laws called every
/// tick), from any dense matrix.
/// \param[in] src  a matrix (rows x n)
/// \param[in] cols  0-based column indices (dim k)
/// \param[out] dst  the columns, in the order of `cols` (rows x k)
template <typename Dst, typename Src>
void CopyColumns(const Src& src, const std::vector<int>& cols, Dst* dst) {
  dst->resize(src.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t c = 0; c < cols.size(); ++c) dst->col(c) = src.col(cols[c]);
}

/// Arm accelerations (n) with the redundant joints' set to qdd_r (|redundant|) and the
/// non-redundant ones solving the task, qdd_n = A_n^-1 (xdd - h - A_r qdd_r) (A: rows x n, h and
/// xdd: rows; rad/s^2, task units /s^2); joints in neither set (locked) get zero.
/// \param[in] partition  the non-redundant and redundant joints (0-based)
/// \param[in] A  the task matrix (rows x n)
/// \param[in] h  the task drift (dim rows)
/// \param[in] xdd  the task acceleration to realize (dim rows)
/// \param[in] qdd_r  the redundant joints' accelerations (dim |partition.redundant|, rad/s^2)
/// \return qdd (dim n, rad/s^2)
Eigen::VectorXd PartitionedAccelerations(const Partition& partition, const Eigen::MatrixXd& A,
                                         const Eigen::VectorXd& h, const Eigen::VectorXd& xdd,
                                         const Eigen::VectorXd& qdd_r);

/// 1-based joint numbers of 0-based indices (for messages and summaries).
/// \param[in] joints  0-based joint indices
/// \return joints + 1, in the same order
std::vector<int> OneBased(const std::vector<int>& joints);

}  // namespace basereact

#endif  // BASEREACT_MODEL_REDUNDANCY_H_

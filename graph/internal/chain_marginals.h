// Marginal covariances of the collapsed problem without inverting its information matrix: the fix blocks
// (east, north, bias) form a chain (block tridiagonal), the speed model (log m, c) couples to all of them (an arrow).
// A forward elimination and a backward sweep give the chain's diagonal, first and second off-diagonal blocks of the
// inverse in O(fixes); the arrow is added back with the Woodbury identity.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace reckon::graph_internal {

struct ChainMarginals {
  std::vector<Eigen::Matrix3d> node;                      ///< Cov of (east_k, north_k, bias_k).
  std::vector<Eigen::Matrix3d> next;                      ///< Cov(block k, block k + 1); size num − 1.
  std::vector<Eigen::Matrix3d> next2;                     ///< Cov(block k, block k + 2); size num − 2.
  std::vector<Eigen::Matrix<double, 3, 2>> global;        ///< Cov(block k, (log m, c)).
  Eigen::Matrix2d speed_model = Eigen::Matrix2d::Zero();  ///< Cov of (log m, c).
};

/// The information matrix cut into the chain's blocks: T (diag: T_kk, upper: T_k,k+1, rows of block k against the
/// columns of block k + 1), the border B (block k against (log m, c)) and the corner D ((log m, c) against itself).
/// Block k is (east_k, north_k, bias_k).
struct ChainBlocks {
  std::vector<Eigen::Matrix3d> diag, upper;
  std::vector<Eigen::Matrix<double, 3, 2>> border;
  Eigen::Matrix2d corner = Eigen::Matrix2d::Zero();

  /// Every block zero, for num_nodes nodes.
  void Clear(std::size_t num_nodes);
};

/// h: the information matrix with columns as InformationMatrix() orders them (2 per node, then one bias per node,
/// then log m, c), num_nodes nodes each owning one bias, cut into its blocks. Returns false when h has a non-zero
/// entry outside the chain + arrow pattern.
bool ReadChainBlocks(const Eigen::SparseMatrix<double>& h, std::size_t num_nodes, ChainBlocks* blocks);

/// The marginals from the blocks (ChainInformation, graph/internal/smoother_problem.h, or ReadChainBlocks). Returns
/// false when a pivot is not positive definite.
bool ComputeChainMarginals(const ChainBlocks& blocks, std::size_t num_nodes, ChainMarginals* out);
/// ReadChainBlocks, then the marginals: false when either fails.
bool ComputeChainMarginals(const Eigen::SparseMatrix<double>& h, std::size_t num_nodes, ChainMarginals* out);

}  // namespace reckon::graph_internal

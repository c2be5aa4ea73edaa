// Selected inversion of a block-tridiagonal matrix with a dense border (graph/internal/chain_marginals.h).
#include "graph/internal/chain_marginals.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace reckon::graph_internal {

namespace {

using Mat3 = Eigen::Matrix3d;
using Mat32 = Eigen::Matrix<double, 3, 2>;

}  // namespace

void ChainBlocks::Clear(std::size_t num_nodes) {
  diag.assign(num_nodes, Mat3::Zero());
  upper.assign(num_nodes > 1 ? num_nodes - 1 : 0, Mat3::Zero());
  border.assign(num_nodes, Mat32::Zero());
  corner.setZero();
}

bool ReadChainBlocks(const Eigen::SparseMatrix<double>& h, std::size_t n, ChainBlocks* b) {
  b->Clear(n);
  // Column index -> (block, slot): positions 2k, 2k+1 -> (k, 0/1); bias 2n + k -> (k, 2); globals 3n + g.
  const auto locate = [n](long col, long* block, int* slot) {
    const long nn = static_cast<long>(n);
    if (col < 2 * nn) {
      *block = col / 2;
      *slot = static_cast<int>(col % 2);
    } else if (col < 3 * nn) {
      *block = col - 2 * nn;
      *slot = 2;
    } else {
      *block = -1;
      *slot = static_cast<int>(col - 3 * nn);
    }
  };
  for (int col = 0; col < h.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(h, col); it; ++it) {
      long bc, br;
      int sc, sr;
      locate(col, &bc, &sc);
      locate(it.row(), &br, &sr);
      if (bc < 0 && br < 0) {
        b->corner(sr, sc) = it.value();
      } else if (bc < 0) {
        b->border[br](sr, sc) = it.value();
      } else if (br < 0) {
        // Transpose of the border; read from the other triangle.
      } else if (br == bc) {
        b->diag[br](sr, sc) = it.value();
      } else if (bc == br + 1) {
        b->upper[br](sr, sc) = it.value();
      } else if (br == bc + 1) {
        // Lower triangle: the transpose of upper[bc].
      } else if (it.value() != 0.0) {
        return false;
      }
    }
  }
  return true;
}

namespace {

// The selected blocks of T⁻¹ (diagonal, first and second off-diagonal) and X = T⁻¹·B.
struct ChainInverse {
  std::vector<Mat32> x;
  std::vector<Mat3> t_inv, t_inv_next, t_inv_next2;
};

// Forward elimination: s_k = T_kk − U_{k−1}ᵀ s_{k−1}⁻¹ U_{k−1}; y = the border carried along (solves T·X = border).
// Backward: X = T⁻¹·border, and the selected blocks of T⁻¹. False when a pivot is not positive definite.
bool InvertChain(const ChainBlocks& b, std::size_t n, ChainInverse* out) {
  const std::vector<Mat3>& upper = b.upper;
  std::vector<Mat3> s_inv(n);
  std::vector<Mat32> y(n);
  for (std::size_t k = 0; k < n; ++k) {
    Mat3 s = b.diag[k];
    Mat32 yk = b.border[k];
    if (k > 0) {
      const Mat3 gain = upper[k - 1].transpose() * s_inv[k - 1];
      s -= gain * upper[k - 1];
      yk -= gain * y[k - 1];
    }
    Eigen::LLT<Mat3> llt(s);
    if (llt.info() != Eigen::Success) return false;
    s_inv[k] = llt.solve(Mat3::Identity());
    y[k] = yk;
  }
  std::vector<Mat32>& x = out->x;
  std::vector<Mat3>& t_inv = out->t_inv;
  std::vector<Mat3>& t_inv_next = out->t_inv_next;
  std::vector<Mat3>& t_inv_next2 = out->t_inv_next2;
  x.resize(n);
  t_inv.resize(n);
  t_inv_next.resize(n > 1 ? n - 1 : 0);
  t_inv_next2.resize(n > 2 ? n - 2 : 0);
  x[n - 1] = s_inv[n - 1] * y[n - 1];
  t_inv[n - 1] = s_inv[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) {
    x[k] = s_inv[k] * (y[k] - upper[k] * x[k + 1]);
    // (T⁻¹)_{k,j} = −s_k⁻¹·U_k·(T⁻¹)_{k+1,j} for every j > k.
    t_inv_next[k] = -s_inv[k] * upper[k] * t_inv[k + 1];
    if (k + 2 < n) t_inv_next2[k] = -s_inv[k] * upper[k] * t_inv_next[k + 1];
    t_inv[k] = s_inv[k] - t_inv_next[k] * upper[k].transpose() * s_inv[k];
  }
  return true;
}

}  // namespace

bool ComputeChainMarginals(const Eigen::SparseMatrix<double>& h, std::size_t num_nodes, ChainMarginals* out) {
  ChainBlocks b;
  return num_nodes > 0 && ReadChainBlocks(h, num_nodes, &b) && ComputeChainMarginals(b, num_nodes, out);
}

bool ComputeChainMarginals(const ChainBlocks& b, std::size_t num_nodes, ChainMarginals* out) {
  const std::size_t n = num_nodes;
  if (n == 0) return false;
  ChainInverse inv;
  if (!InvertChain(b, n, &inv)) return false;
  const std::vector<Mat32>& x = inv.x;
  // Woodbury for the border: Σ_GG = (D − Bᵀ·X)⁻¹, Σ_TG = −X·Σ_GG, Σ_TT = T⁻¹ + X·Σ_GG·Xᵀ.
  Eigen::Matrix2d schur = b.corner;
  for (std::size_t k = 0; k < n; ++k) schur -= b.border[k].transpose() * x[k];
  Eigen::LLT<Eigen::Matrix2d> llt(schur);
  if (llt.info() != Eigen::Success) return false;
  out->speed_model = llt.solve(Eigen::Matrix2d::Identity());
  out->node.resize(n);
  out->next.resize(n > 1 ? n - 1 : 0);
  out->next2.resize(n > 2 ? n - 2 : 0);
  out->global.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    out->global[k] = -x[k] * out->speed_model;
    out->node[k] = inv.t_inv[k] + x[k] * out->speed_model * x[k].transpose();
    if (k + 1 < n) out->next[k] = inv.t_inv_next[k] + x[k] * out->speed_model * x[k + 1].transpose();
    if (k + 2 < n) out->next2[k] = inv.t_inv_next2[k] + x[k] * out->speed_model * x[k + 2].transpose();
  }
  return true;
}

}  // namespace reckon::graph_internal

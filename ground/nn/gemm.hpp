// ground/nn/gemm.hpp - C (+)= A * B through Eigen's GEMM, cut into panels so that Eigen's
// packing buffers stay below EIGEN_STACK_ALLOCATION_LIMIT (they then live on the stack):
// no heap allocation on the training hot path (tests/test_nn_nomalloc.cpp).
//
// Eigen packs a kc x mc panel of A and a kc x nc panel of B per product; for the wide
// batches of the trainer (n = thousands of columns) it would take them from the heap.
// Cutting the inner dimension into chunks of kc <= panel / m (elements) and the rows and
// columns into chunks of mc, nc <= panel / kc bounds both panels, whatever blocking
// Eigen picks inside a chunk. The extra passes over C
// cost a few per cent at the trainer's sizes (bench_nn).
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace pinpoint::nn {

inline constexpr Eigen::Index kGemmPanelBytes = 96 * 1024;  // < 128 KiB stack limit

template <class DA, class DB, class DC>
void gemm(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, const Eigen::MatrixBase<DC>& C_,
          bool accumulate) {
  using S = typename DC::Scalar;
  auto& C = const_cast<Eigen::MatrixBase<DC>&>(C_);
  const Eigen::Index m = A.rows();
  const Eigen::Index k = A.cols();
  const Eigen::Index n = B.cols();
  if (k == 0 || m == 0 || n == 0) {
    if (!accumulate) {
      C.setZero();
    }
    return;
  }
  const Eigen::Index elems = kGemmPanelBytes / static_cast<Eigen::Index>(sizeof(S));
  const Eigen::Index kc = std::min(k, std::max<Eigen::Index>(8, (elems / std::max<Eigen::Index>(m, 1)) / 8 * 8));
  const Eigen::Index nc = std::min(n, std::max<Eigen::Index>(8, elems / kc));
  const Eigen::Index mc = std::min(m, std::max<Eigen::Index>(8, (elems / kc) / 8 * 8));
  for (Eigen::Index m0 = 0; m0 < m; m0 += mc) {
    const Eigen::Index mb = std::min(mc, m - m0);
    for (Eigen::Index n0 = 0; n0 < n; n0 += nc) {
      const Eigen::Index nb = std::min(nc, n - n0);
      for (Eigen::Index k0 = 0; k0 < k; k0 += kc) {
        const Eigen::Index kb = std::min(kc, k - k0);
        auto c = C.block(m0, n0, mb, nb);
        if (k0 == 0 && !accumulate) {
          c.noalias() = A.block(m0, k0, mb, kb) * B.block(k0, n0, kb, nb);
        } else {
          c.noalias() += A.block(m0, k0, mb, kb) * B.block(k0, n0, kb, nb);
        }
      }
    }
  }
}

}  // namespace pinpoint::nn

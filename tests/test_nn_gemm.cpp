// The panelled GEMM helper against Eigen's plain product: every chunking path (rows,
// inner dimension, columns), transposed operands, blocks as destinations, accumulate.
#include <gtest/gtest.h>

#include "ground/nn/gemm.hpp"
#include "ground/nn/tensor.hpp"
#include "nn_gradcheck.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;
using namespace pinpoint::nn::test;

namespace {

void check(Eigen::Index m, Eigen::Index k, Eigen::Index n, uint64_t seed) {
  Rng rng(seed);
  Mat<double> A(m, k), Bt(n, k), C0(m, n);
  fill_normal(A, rng, 1.0);
  fill_normal(Bt, rng, 1.0);
  fill_normal(C0, rng, 1.0);
  const Mat<double> ref = A * Bt.transpose();
  Mat<double> C = C0;
  gemm(A, Bt.transpose(), C, false);
  EXPECT_LE((C - ref).cwiseAbs().maxCoeff(), 1e-12 * static_cast<double>(k)) << m << " " << k << " " << n;
  C = C0;
  gemm(A, Bt.transpose(), C, true);
  EXPECT_LE((C - C0 - ref).cwiseAbs().maxCoeff(), 1e-12 * static_cast<double>(k));
  // Into a block of a larger matrix (outer stride != rows), transposed lhs.
  Mat<double> big = Mat<double>::Zero(m + 3, n + 2);
  const Mat<double> At = A.transpose();
  gemm(At.transpose(), Bt.transpose(), big.block(2, 1, m, n), false);
  EXPECT_LE((big.block(2, 1, m, n) - ref).cwiseAbs().maxCoeff(), 1e-12 * static_cast<double>(k));
  EXPECT_EQ(big.row(0).norm() + big.col(0).norm(), 0.0);
}

}  // namespace

TEST(NnGemm, MatchesPlainProductOnEveryChunkingPath) {
  check(5000, 9, 4, 1);     // rows and inner dimension cut
  check(219, 144, 500, 2);  // inner dimension and columns cut
  check(4, 20000, 9, 3);    // long inner dimension (weight gradients)
  check(7, 5, 3, 4);        // one panel
}

TEST(NnGemm, EmptyInnerDimension) {
  Mat<double> A(3, 0), B(0, 4), C = Mat<double>::Ones(3, 4);
  gemm(A, B, C, true);
  EXPECT_EQ(C.sum(), 12.0);
  gemm(A, B, C, false);
  EXPECT_EQ(C.sum(), 0.0);
}

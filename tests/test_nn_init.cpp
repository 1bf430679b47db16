// Orthogonal initialisation: orthonormal rows/columns times the gain, reproducible from
// the seed, and the policy's init (per-gate GRU blocks, zero biases, small output).
#include <gtest/gtest.h>

#include "ground/nn/init.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;

TEST(NnInit, OrthogonalTallAndWide) {
  Rng rng(1);
  Mat<double> tall(12, 5), wide(4, 9);
  init_orthogonal(tall, 2.0, rng);
  init_orthogonal(wide, 0.5, rng);
  EXPECT_LE((tall.transpose() * tall - 4.0 * Mat<double>::Identity(5, 5)).norm(), 1e-12);
  EXPECT_LE((wide * wide.transpose() - 0.25 * Mat<double>::Identity(4, 4)).norm(), 1e-12);
}

TEST(NnInit, SameSeedSameWeightsOtherSeedOtherWeights) {
  PolicyNet<float> a, b, c;
  Rng ra(5), rb(5), rc(6);
  init_policy(a, ra);
  init_policy(b, rb);
  init_policy(c, rc);
  EXPECT_EQ(a.gru.W_hh, b.gru.W_hh);
  EXPECT_EQ(a.conv1.W, b.conv1.W);
  EXPECT_NE(a.gru.W_hh, c.gru.W_hh);
}

TEST(NnInit, PolicyBlocksAndGains) {
  PolicyNet<double> p;
  Rng rng(2);
  InitGains g;
  init_policy(p, rng, g);
  const int H = p.gru.hidden;
  for (int gate = 0; gate < 3; ++gate) {
    const Mat<double> hh = p.gru.W_hh.middleRows(gate * H, H);
    EXPECT_LE((hh * hh.transpose() - Mat<double>::Identity(H, H)).norm(), 1e-10) << gate;
    const Mat<double> ih = p.gru.W_ih.middleRows(gate * H, H);  // 73 x 144: orthonormal rows
    EXPECT_LE((ih * ih.transpose() - Mat<double>::Identity(H, H)).norm(), 1e-10) << gate;
  }
  EXPECT_EQ(p.gru.b_ih.norm() + p.gru.b_hh.norm() + p.fc1.b.norm() + p.conv2.b.norm(), 0.0);
  const Mat<double> w3 = p.fc3.W;  // 3 x 30, rows of norm 0.01
  EXPECT_LE((w3 * w3.transpose() - 1e-4 * Mat<double>::Identity(3, 3)).norm(), 1e-12);
  const Mat<double> c1 = p.conv1.W;  // 4 x 9: orthogonal rows times sqrt(2)
  EXPECT_LE((c1 * c1.transpose() - 2.0 * Mat<double>::Identity(4, 4)).norm(), 1e-10);
}

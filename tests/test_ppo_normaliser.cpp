// Running observation statistics: batch merges equal the one-pass statistics, the image
// is pooled over pixels, and the frozen Normalisation is what the flight blob takes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ground/ppo/normaliser.hpp"
#include "common/rng.hpp"

using namespace pinpoint;
using namespace pinpoint::ppo;

TEST(PpoNormaliser, MergedBatchesEqualOnePass) {
  Rng rng(3);
  std::vector<float> x(2 * 1000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>((i % 2 ? 50.0 : -3.0) + (i % 2 ? 7.0 : 0.5) * rng.normal());
  RunningMeanVar a(2), b(2);
  a.update(x.data(), 1000);
  b.update(x.data(), 137);
  b.update(x.data() + 2 * 137, 500);
  b.update(x.data() + 2 * 637, 363);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.mean(i), b.mean(i), 1e-9);
    EXPECT_NEAR(a.var(i), b.var(i), 1e-7 * a.var(i));
  }
  EXPECT_NEAR(a.mean(1), 50.0, 0.7);
  EXPECT_NEAR(std::sqrt(a.var(1)), 7.0, 0.5);
  EXPECT_DOUBLE_EQ(b.count(), 1000.0);
}

TEST(PpoNormaliser, FrozenNormalisationStandardisesInputs) {
  Rng rng(4);
  const int P = 16, F = 200;
  std::vector<float> px(P * F), av(2 * F);
  for (auto& v : px) v = static_cast<float>(0.3 + 0.1 * rng.normal());
  for (int f = 0; f < F; ++f) {
    av[2 * f] = static_cast<float>(3000.0 + 300.0 * rng.normal());
    av[2 * f + 1] = static_cast<float>(-25.0 + 3.0 * rng.normal());
  }
  ObservationNormaliser n;
  const auto n0 = n.frozen();  // before any data: identity
  EXPECT_EQ(n0.image_offset, 0.0f);
  EXPECT_EQ(n0.image_scale, 1.0f);
  n.update(px.data(), F, P, av.data());
  const auto z = n.frozen();
  double m = 0.0, s = 0.0;
  for (float v : px) {
    const double u = (v - z.image_offset) * z.image_scale;
    m += u;
    s += u * u;
  }
  EXPECT_NEAR(m / px.size(), 0.0, 1e-4);
  EXPECT_NEAR(s / px.size(), 1.0, 1e-3);
  EXPECT_NEAR(z.altitude_offset, 3000.0, 40.0);
  EXPECT_NEAR(1.0 / z.altitude_scale, 300.0, 30.0);
  EXPECT_NEAR(z.vz_offset, -25.0, 0.5);
}

TEST(PpoNormaliser, RestoredStateContinuesBitIdentically) {
  Rng rng(5);
  std::vector<float> x(3 * 300);
  for (auto& v : x) v = static_cast<float>(rng.normal());
  RunningMeanVar a(3);
  a.update(x.data(), 100);
  RunningMeanVar b(3);
  b.restore(a.count(), {a.mean(0), a.mean(1), a.mean(2)}, {a.m2(0), a.m2(1), a.m2(2)});
  a.update(x.data() + 300, 200);
  b.update(x.data() + 300, 200);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.mean(i), b.mean(i));
    EXPECT_EQ(a.var(i), b.var(i));
  }
  EXPECT_THROW(b.restore(1.0, {0.0}, {0.0}), std::invalid_argument);
}

#include "common/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace pinpoint;

TEST(Rng, SameSeedSameBits) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, KnownFirstOutputsPinTheAlgorithm) {
  // xoshiro256** seeded through splitmix64 from 0: recomputed here from the published
  // definitions, so a change of algorithm (and of every stored result) shows up.
  // Seeding: the first four outputs of splitmix64 started at the seed (Vigna's
  // reference code: z = (x += 0x9E3779B97F4A7C15), then the finaliser).
  uint64_t x = 0;
  uint64_t s[4];
  auto splitmix_next = [&x]() {
    uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  for (auto& v : s) v = splitmix_next();
  auto rotl = [](uint64_t v, int k) { return (v << k) | (v >> (64 - k)); };
  Rng r(0);
  for (int i = 0; i < 10; ++i) {
    const uint64_t expect = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    EXPECT_EQ(r.next_u64(), expect);
  }
  // splitmix64 reference value (Vigna's test vector for seed 0 after one increment).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFULL);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(7);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.02);
  EXPECT_NEAR(var, 25.0 / 12.0, 0.03);
}

TEST(Rng, NormalMoments) {
  Rng r(9);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
}

TEST(Rng, UniformIndexCoversAllValuesEvenly) {
  Rng r(11);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) counts[r.uniform_index(3)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Rng, DerivedStreamsDiffer) {
  std::set<uint64_t> seen;
  for (uint64_t i = 0; i < 1000; ++i) seen.insert(derive_seed(1, i));
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_NE(derive_seed(1, 0), derive_seed(2, 0));
}

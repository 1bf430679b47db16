// Value targets and advantages: discounted returns with separate shaping/terminal
// discounts, truncation bootstrap, GAE(lambda) against its definition, normalisation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ground/ppo/returns.hpp"

using namespace pinpoint::ppo;

namespace {
struct Ep {
  std::vector<float> s{0.1f, -0.2f, 0.3f, 0.05f}, term{0.0f, 0.0f, 0.0f, 10.0f}, v{1.0f, 2.0f, 0.5f, -1.0f};
  std::vector<float> adv = std::vector<float>(4), ret = std::vector<float>(4);
  EpisodeRewards e() { return EpisodeRewards{s.data(), term.data(), v.data(), 4, true, 0.0f}; }
};
}  // namespace

TEST(PpoReturns, DiscountedReturnWithOneDiscount) {
  Ep x;
  ReturnsConfig c;
  c.gamma = 0.9;
  compute_returns(c, x.e(), x.adv.data(), x.ret.data());
  for (int t = 0; t < 4; ++t) {
    double R = 0.0;
    for (int k = t; k < 4; ++k) R += std::pow(0.9, k - t) * (x.s[k] + x.term[k]);
    EXPECT_NEAR(x.ret[t], R, 1e-5);
    EXPECT_NEAR(x.adv[t], R - x.v[t], 1e-5);
  }
}

TEST(PpoReturns, SeparateTerminalDiscount) {
  Ep x;
  ReturnsConfig c;
  c.gamma = 0.9;
  c.gamma_terminal = 0.999;
  ASSERT_TRUE(c.validate().empty());
  compute_returns(c, x.e(), x.adv.data(), x.ret.data());
  for (int t = 0; t < 4; ++t) {
    double R = std::pow(0.999, 3 - t) * 10.0;
    for (int k = t; k < 4; ++k) R += std::pow(0.9, k - t) * x.s[k];
    EXPECT_NEAR(x.ret[t], R, 1e-5) << t;
  }
  // And it differs from the single-discount result at t = 0.
  std::vector<float> a1(4), r1(4);
  c.gamma_terminal = -1.0;
  compute_returns(c, x.e(), a1.data(), r1.data());
  EXPECT_GT(x.ret[0] - r1[0], 2.0);
}

TEST(PpoReturns, TruncatedEpisodeBootstraps) {
  Ep x;
  ReturnsConfig c;
  c.gamma = 0.5;
  EpisodeRewards e = x.e();
  e.terminated = false;
  e.value_boot = 4.0f;
  compute_returns(c, e, x.adv.data(), x.ret.data());
  EXPECT_NEAR(x.ret[3], 0.05 + 10.0 + 0.5 * 4.0, 1e-5);
}

TEST(PpoReturns, GaeMatchesDefinitionAndLambdaOneIsMonteCarlo) {
  Ep x;
  ReturnsConfig c;
  c.gamma = 0.95;
  c.gae = true;
  c.lambda = 0.8;
  compute_returns(c, x.e(), x.adv.data(), x.ret.data());
  for (int t = 0; t < 4; ++t) {
    double A = 0.0;
    for (int k = t; k < 4; ++k) {
      const double vn = k + 1 < 4 ? x.v[k + 1] : 0.0;
      const double delta = x.s[k] + x.term[k] + 0.95 * vn - x.v[k];
      A += std::pow(0.95 * 0.8, k - t) * delta;
    }
    EXPECT_NEAR(x.adv[t], A, 1e-5);
    EXPECT_NEAR(x.ret[t], A + x.v[t], 1e-5);
  }
  std::vector<float> a_mc(4), r_mc(4), a1(4), r1(4);
  ReturnsConfig mc;
  mc.gamma = 0.95;
  compute_returns(mc, x.e(), a_mc.data(), r_mc.data());
  c.lambda = 1.0;
  compute_returns(c, x.e(), a1.data(), r1.data());
  for (int t = 0; t < 4; ++t) EXPECT_NEAR(a1[t], a_mc[t], 1e-5);
}

TEST(PpoReturns, ValidationRejectsGaeWithTerminalDiscount) {
  ReturnsConfig c;
  c.gae = true;
  c.gamma_terminal = 0.99;
  EXPECT_FALSE(c.validate().empty());
  c.gae = false;
  EXPECT_TRUE(c.validate().empty());
  c.gamma = 1.5;
  EXPECT_FALSE(c.validate().empty());
}

TEST(PpoReturns, AdvantageNormalisation) {
  std::vector<float> a{1.0f, 2.0f, 3.0f, 6.0f};
  normalise_advantages(a.data(), 4);
  double m = 0.0, v = 0.0;
  for (float x : a) m += x;
  m /= 4;
  for (float x : a) v += (x - m) * (x - m);
  EXPECT_NEAR(m, 0.0, 1e-6);
  EXPECT_NEAR(v / 4, 1.0, 1e-5);
}

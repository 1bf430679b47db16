// The whole PPO loss (clipped surrogate + value + entropy) through the Gaussian head,
// the critic and a 60-step GRU unroll of the CNN-GRU policy, in double, against
// finite differences; plus the loss's bookkeeping (clip fraction, KL, padding).
#include <gtest/gtest.h>

#include "ground/nn/init.hpp"
#include "ground/ppo/adam.hpp"
#include "ground/ppo/ppo_loss.hpp"
#include "nn_gradcheck.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;
using namespace pinpoint::ppo;
using namespace pinpoint::nn::test;

namespace {

struct Fixture {
  PolicyNet<double> policy;
  DiagGaussian<double> head{3, -0.5};
  Mlp<double> critic{{5, 60, 17, 5, 1}, "critic"};
  Dense<double> aux{PolicyNet<double>::kHidden, kAuxTargets, Activation::kLinear, "aux"};
  WindowBatch<double> b;
  PpoLossWork<double> w;
  LossCoefficients c{0.2, 0.5, 0.01};
  ParamList<double> ps;

  Fixture(int T, int B, uint64_t seed) {
    Rng rng(seed);
    init_policy(policy, rng, InitGains{1.4142135623730951, 1.0, 1.0, 1.0});
    init_mlp(critic, rng, 1.4142135623730951, 1.0);
    policy.collect(ps);
    head.collect(ps);
    critic.collect(ps);
    aux.collect(ps);
    for (const auto& p : ps) {  // non-zero biases and log-std spread
      for (Eigen::Index i = 0; i < p.size; ++i) p.value[i] += 0.05 * rng.normal();
    }
    b.resize(T, B, 5);
    fill_normal(b.image, rng, 1.0);
    fill_normal(b.vec, rng, 1.0);
    fill_normal(b.critic, rng, 1.0);
    fill_normal(b.h0, rng, 0.3);
    fill_normal(b.adv, rng, 1.0);
    fill_normal(b.ret, rng, 1.0);
    fill_normal(b.teacher, rng, 0.5);
    fill_normal(b.aux_target, rng, 0.5);
    fill_normal(aux.W, rng, 0.2);
    b.keep.setOnes();
    b.valid.setOnes();
    // Actions and old log-probs near the current policy: ratios spread around 1, a good
    // share of them clipped.
    const Mat<double> mu = policy.forward(b.image, b.vec, b.h0, b.keep, T, B);
    head.sample(mu, rng, b.action);
    Mat<double> lp;
    head.log_prob(mu, b.action, lp);
    for (Eigen::Index j = 0; j < lp.cols(); ++j) b.logp_old(0, j) = lp(0, j) + 0.25 * rng.normal();
  }
  double loss() { return ppo_loss(policy, head, critic, &aux, b, c, false, w).total; }
  LossStats grads() {
    zero_grads(ps);
    return ppo_loss(policy, head, critic, &aux, b, c, true, w);
  }
};

}  // namespace

TEST(PpoLoss, GradientThrough60StepUnrollMatchesFiniteDifferences) {
  Fixture f(60, 2, 41);
  // Window 1 is the last piece of an episode: 25 valid steps, then padding.
  for (int t = 25; t < 60; ++t) f.b.valid(0, t * 2 + 1) = 0.0;
  const LossStats st = f.grads();
  std::printf("[ppo-loss] total %.4f policy %.4f value %.4f entropy %.4f kl %.4f clip %.3f\n", st.total, st.policy,
              st.value, st.entropy, st.kl, st.clip_fraction);
  EXPECT_GT(st.clip_fraction, 0.1);  // both branches of the min are exercised
  EXPECT_LT(st.clip_fraction, 0.9);
  auto loss = [&] { return f.loss(); };
  double worst = 0.0;
  for (const auto& p : f.ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss, 6);
    report(std::string("ppo ") + p.name, r);
    EXPECT_LE(r.max_rel, 1e-6) << p.name;
    worst = std::max(worst, r.max_rel);
  }
  std::printf("[gradcheck] full PPO loss worst tensor max rel %.3e\n", worst);
}

// The privileged-training terms: imitation of a teacher's action and the auxiliary state
// head on the GRU outputs, with the policy gradient scaled down, through the same unroll.
TEST(PpoLoss, ImitationAndAuxiliaryGradientsMatchFiniteDifferences) {
  // Seed 46: with the tenth vector row (weight format 7) the draws moved, and seed 44's
  // put one conv4 pre-activation on a kink within the finite-difference step (conv4.bias
  // off by 1e-4, every other tensor within 1e-8); the net here reads 2 of the rows.
  Fixture f(60, 2, 46);
  for (int t = 30; t < 60; ++t) f.b.valid(0, t * 2 + 1) = 0.0;
  f.c.policy_gradient = 0.25;
  f.c.imitation = 0.7;
  f.c.aux = 0.3;
  const LossStats st = f.grads();
  EXPECT_GT(st.imitation, 0.0);
  EXPECT_GT(st.aux, 0.0);
  // The reported terms are the means of the stated sums over the valid steps.
  const Mat<double> mu = f.policy.forward(f.b.image, f.b.vec, f.b.h0, f.b.keep, 60, 2);
  Mat<double> y(kAuxTargets, mu.cols());
  f.aux.forward(f.policy.hidden(), y);
  double im = 0.0, ax = 0.0, n = 0.0;
  for (Eigen::Index j = 0; j < mu.cols(); ++j) {
    if (f.b.valid(0, j) == 0.0) continue;
    n += 1.0;
    im += (mu.col(j) - f.b.teacher.col(j)).squaredNorm();
    ax += (y.col(j) - f.b.aux_target.col(j)).squaredNorm();
  }
  EXPECT_NEAR(st.imitation, im / n, 1e-12);
  EXPECT_NEAR(st.aux, ax / n, 1e-12);
  auto loss = [&] { return f.loss(); };
  for (const auto& p : f.ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss, 6);
    report(std::string("ppo+im+aux ") + p.name, r);
    EXPECT_LE(r.max_rel, 1e-6) << p.name;
  }
  // Pure imitation (c_pg = 0, no value or entropy term): the log-std gets no gradient.
  f.c.policy_gradient = 0.0;
  f.c.value = 0.0;
  f.c.entropy = 0.0;
  f.grads();
  EXPECT_EQ(f.head.dlog_std.norm(), 0.0);
  EXPECT_GT(f.policy.fc3.dW.norm(), 0.0);
}

TEST(PpoLoss, PaddingAndClippedStepsCarryNoGradient) {
  Fixture f(6, 2, 42);
  f.b.valid.setZero();
  f.b.valid(0, 0) = 1.0;  // one valid step: t = 0, window 0
  f.grads();
  const Mat<double> g_one = f.policy.fc3.dW;
  // Changing everything about a padded step changes neither loss nor gradient.
  const double l0 = f.loss();
  f.b.adv(0, 5) += 3.0;
  f.b.ret(0, 7) -= 2.0;
  f.b.action(1, 9) += 1.0;
  f.b.teacher(2, 9) += 1.0;
  f.b.aux_target(0, 11) -= 1.0;
  EXPECT_DOUBLE_EQ(f.loss(), l0);
  f.grads();
  EXPECT_LE((f.policy.fc3.dW - g_one).norm(), 1e-15);
  // A clipped step (ratio far above 1 + eps with A > 0) has no policy gradient.
  f.b.adv(0, 0) = 1.0;
  f.b.logp_old(0, 0) -= 5.0;
  f.c.value = 0.0;
  f.c.entropy = 0.0;
  const LossStats st = f.grads();
  EXPECT_DOUBLE_EQ(st.clip_fraction, 1.0);
  EXPECT_EQ(f.policy.fc3.dW.norm(), 0.0);
  EXPECT_EQ(f.head.dlog_std.norm(), 0.0);
}

TEST(PpoLoss, KlIsZeroForTheSamePolicyAndPositiveOtherwise) {
  Fixture f(5, 3, 43);
  Mat<double> lp;
  const Mat<double> mu = f.policy.forward(f.b.image, f.b.vec, f.b.h0, f.b.keep, 5, 3);
  f.head.log_prob(mu, f.b.action, lp);
  f.b.logp_old = lp;
  LossStats st = ppo_loss(f.policy, f.head, f.critic, &f.aux, f.b, f.c, false, f.w);
  EXPECT_NEAR(st.kl, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(st.clip_fraction, 0.0);
  f.head.log_std.array() += 0.1;
  st = ppo_loss(f.policy, f.head, f.critic, &f.aux, f.b, f.c, false, f.w);
  EXPECT_GT(st.kl, 1e-4);
}

TEST(PpoGaussian, LogProbAndEntropyMatchClosedForms) {
  DiagGaussian<double> g(3, 0.0);
  g.log_std << 0.1, -0.3, 0.7;
  Mat<double> mu(3, 1), a(3, 1), lp;
  mu << 0.5, -1.0, 2.0;
  a << 0.2, -0.5, 1.0;
  g.log_prob(mu, a, lp);
  double ref = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double s = std::exp(g.log_std[i]);
    ref += -0.5 * std::pow((a(i, 0) - mu(i, 0)) / s, 2) - std::log(s) - 0.5 * std::log(2 * M_PI);
  }
  EXPECT_NEAR(lp(0, 0), ref, 1e-14);
  EXPECT_NEAR(g.entropy(), 0.5 * 3 * (1 + std::log(2 * M_PI)) + 0.5, 1e-14);
  // Sampling: empirical std matches exp(log_std).
  Rng rng(1);
  Mat<double> m0 = Mat<double>::Zero(3, 20000), s;
  g.sample(m0, rng, s);
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(s.row(i).array().square().mean());
    EXPECT_NEAR(sd, std::exp(g.log_std[i]), 0.03 * std::exp(g.log_std[i]));
  }
}

// The recurrence can learn to remember through the auxiliary term: a sign shown on one
// vector input at the first step of each 20-step window only is regressed by the head at
// every step; after 250 Adam steps the last step's error is a small part of a constant
// guess's (1). A check that the GRU unroll, its gradient and the head can carry an
// episode's hidden quantity (the engine failure is one) through time.
TEST(PpoLoss, AuxiliaryHeadLearnsABitShownOnlyAtTheFirstStep) {
  const int T = 20, B = 16;
  PolicyNet<float> policy;
  DiagGaussian<float> head{3, -2.5f};
  Mlp<float> critic{{5, 60, 17, 5, 1}, "critic"};
  Dense<float> aux{PolicyNet<float>::kHidden, kAuxTargets, Activation::kLinear, "aux"};
  Rng rng(3);
  init_policy(policy, rng);
  init_mlp(critic, rng, 1.4142135623730951, 1.0);
  init_orthogonal(aux.W, 1.0, rng);
  ParamList<float> ps;
  policy.collect(ps);
  head.collect(ps);
  critic.collect(ps);
  aux.collect(ps);
  Adam adam(ps, AdamConfig{});
  WindowBatch<float> b;
  b.resize(T, B, 5);
  PpoLossWork<float> w;
  LossCoefficients c;
  c.policy_gradient = c.value = c.entropy = c.imitation = 0.0;
  c.aux = 0.5;
  double last_mse = 0.0;
  for (int it = 0; it < 250; ++it) {
    fill_normal(b.image, rng, 1.0);
    for (Mat<float>* m : {&b.vec, &b.critic, &b.h0, &b.action, &b.teacher, &b.logp_old, &b.adv, &b.ret, &b.aux_target})
      m->setZero();
    b.keep.setOnes();
    b.valid.setOnes();
    for (int k = 0; k < B; ++k) {
      const float s = rng.uniform() < 0.5 ? -1.0f : 1.0f;
      b.vec(0, k) = s;  // step 0 only
      for (int t = 0; t < T; ++t) b.aux_target(9, t * B + k) = s;
    }
    zero_grads(ps);
    ppo_loss(policy, head, critic, &aux, b, c, true, w);
    adam.step(1e-3);
    Mat<float> y(kAuxTargets, T * B);
    aux.forward(policy.hidden(), y);
    last_mse = 0.0;
    for (int k = 0; k < B; ++k) {
      const double d = y(9, (T - 1) * B + k) - b.aux_target(9, (T - 1) * B + k);
      last_mse += d * d / B;
    }
  }
  EXPECT_LT(last_mse, 0.1) << "the head did not learn what the first step showed";
}

// The PPO updater: it learns a toy task, its adaptive clip and KL early stop act as
// configured, its diagnostics are the loss's, and bad configurations are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "ppo_toy.hpp"

using namespace pinpoint;
using namespace pinpoint::ppo;
using namespace pinpoint::ppo::test;

TEST(PpoUpdate, AdaptiveClipRule) {
  PpoConfig c;  // target 0.008, above 2, factor 1.5, clip in [0.02, 0.3]
  EXPECT_DOUBLE_EQ(adapt_clip(c, 0.2, 0.008), 0.2);
  EXPECT_DOUBLE_EQ(adapt_clip(c, 0.2, 0.02), 0.2 / 1.5);
  EXPECT_NEAR(adapt_clip(c, 0.1, 0.001), 0.15, 1e-15);
  EXPECT_DOUBLE_EQ(adapt_clip(c, 0.25, 0.001), 0.3);
  EXPECT_DOUBLE_EQ(adapt_clip(c, 0.021, 1.0), 0.02);
  c.adaptive_clip = false;
  EXPECT_DOUBLE_EQ(adapt_clip(c, 0.2, 1.0), 0.2);
}

TEST(PpoUpdate, LearnsTheToyTask) {
  Toy toy(1);
  PpoConfig c;
  c.lr = 1e-2;
  c.epochs = 4;
  c.minibatches = 2;
  c.returns.gamma = 0.5;
  PpoUpdater up(toy.policy, toy.head, toy.critic, c, 7);
  Rng rng(2);
  double first = 0.0, last = 0.0;
  for (int u = 0; u < 16; ++u) {
    RolloutStorage r(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden);
    const double dist = toy.rollout(r, 4, 30, rng);
    if (u == 0) first = dist;
    last = dist;
    const UpdateDiagnostics d = up.update(r);
    EXPECT_TRUE(std::isfinite(d.policy_loss) && std::isfinite(d.value_loss) && std::isfinite(d.kl));
    EXPECT_GE(d.kl, 0.0);
    EXPECT_NEAR(d.entropy, static_cast<double>(toy.head.entropy()), 0.05);
    EXPECT_GE(d.clip_fraction, 0.0);
    EXPECT_LE(d.clip_fraction, 1.0);
    EXPECT_GE(d.next_clip, c.clip_min);
    EXPECT_LE(d.next_clip, c.clip_max);
  }
  std::printf("[ppo-toy] mean |mu - a*|: first rollout %.3f, last %.3f\n", first, last);
  EXPECT_LT(last, 0.6 * first);
}

TEST(PpoUpdate, KlEarlyStopEndsTheEpochLoop) {
  for (double stop : {0.0, 1.0}) {
    Toy toy(3);
    PpoConfig c;
    c.lr = 3e-2;  // big steps: the KL runs far past the target
    c.epochs = 6;
    c.minibatches = 2;
    c.kl_stop_factor = stop;
    PpoUpdater up(toy.policy, toy.head, toy.critic, c, 7);
    Rng rng(4);
    RolloutStorage r(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden);
    toy.rollout(r, 4, 30, rng);
    const UpdateDiagnostics d = up.update(r);
    std::printf(
        "[ppo-early-stop] factor %.1f: epochs %d, steps %d, kl %.4f, stopped %d, "
        "next clip %.3f\n",
        stop, d.epochs_run, d.minibatch_steps, d.kl, d.early_stopped ? 1 : 0, d.next_clip);
    if (stop > 0.0) {
      EXPECT_TRUE(d.early_stopped);
      EXPECT_LT(d.minibatch_steps, 12);
      EXPECT_GT(d.kl, c.kl_target);
    } else {
      EXPECT_FALSE(d.early_stopped);
      EXPECT_EQ(d.minibatch_steps, 12);
      EXPECT_EQ(d.epochs_run, 6);
      EXPECT_LT(d.next_clip, c.clip_init);  // the KL was far above target: clip shrank
    }
  }
}

TEST(PpoUpdate, RefusesInvalidConfigurations) {
  Toy toy(5);
  PpoConfig c;
  c.clip_min = 0.5;  // > clip_max
  EXPECT_THROW(PpoUpdater(toy.policy, toy.head, toy.critic, c, 1), std::invalid_argument);
  c = PpoConfig{};
  c.returns.gae = true;
  c.returns.gamma_terminal = 0.999;
  EXPECT_THROW(PpoUpdater(toy.policy, toy.head, toy.critic, c, 1), std::invalid_argument);
}

TEST(PpoUpdate, SameSeedSameUpdate) {
  float w[2];
  for (int k = 0; k < 2; ++k) {
    Toy toy(6);
    PpoConfig c;
    PpoUpdater up(toy.policy, toy.head, toy.critic, c, 11);
    Rng rng(12);
    RolloutStorage r(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden);
    toy.rollout(r, 3, 20, rng);
    up.update(r);
    w[k] = toy.policy.gru.W_hh(10, 20) + toy.critic.layers[0].W(3, 2);
  }
  EXPECT_EQ(w[0], w[1]);
}

TEST(PpoUpdate, GradientNormClippingIsApplied) {
  // One minibatch step: Adam's first moment is (1 - beta1) * the gradient it was given.
  for (double max_norm : {0.0, 1e-3}) {
    Toy toy(8);
    PpoConfig c;
    c.epochs = 1;
    c.minibatches = 1;
    c.max_grad_norm = max_norm;
    PpoUpdater up(toy.policy, toy.head, toy.critic, c, 3);
    Rng rng(5);
    RolloutStorage r(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden);
    toy.rollout(r, 2, 20, rng);
    const UpdateDiagnostics d = up.update(r);
    ASSERT_EQ(d.minibatch_steps, 1);
    ASSERT_GT(d.grad_norm, 1e-2);
    const double applied = up.optimiser().m().norm() / (1.0 - c.adam.beta1);
    EXPECT_NEAR(applied, max_norm > 0.0 ? max_norm : d.grad_norm, 1e-3 * applied) << max_norm;
  }
}

// Shards: a minibatch split over replicas gives the unsplit update up to float addition
// order, and the same bits whatever the thread count.
TEST(PpoUpdate, ShardedMinibatchesMatchTheWholeAndIgnoreTheThreadCount) {
  std::vector<float> params[3];
  UpdateDiagnostics diag[3];
  const int shards[3] = {1, 3, 3};
  const int threads[3] = {1, 1, 2};
  for (int k = 0; k < 3; ++k) {
    Toy toy(6);
    PpoConfig c;
    c.epochs = 2;
    c.minibatches = 2;
    c.window = 7;
    c.entropy_coef = 0.01;
    c.shards = shards[k];
    c.threads = threads[k];
    PpoUpdater up(toy.policy, toy.head, toy.critic, c, 11);
    Rng rng(12);
    RolloutStorage r(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden);
    toy.rollout(r, 5, 20, rng);
    diag[k] = up.update(r);
    for (const auto& p : up.params()) params[k].insert(params[k].end(), p.value, p.value + p.size);
  }
  ASSERT_EQ(params[0].size(), params[1].size());
  EXPECT_EQ(params[1], params[2]);  // threads change nothing
  EXPECT_EQ(diag[1].kl, diag[2].kl);
  double worst = 0.0;
  for (std::size_t i = 0; i < params[0].size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(params[0][i] - params[1][i])));
  }
  EXPECT_LT(worst, 1e-5);  // 4 Adam steps of lr 3e-4: only rounding differs
  EXPECT_NEAR(diag[0].kl, diag[1].kl, 1e-6 + 1e-3 * diag[0].kl);
  EXPECT_NEAR(diag[0].policy_loss, diag[1].policy_loss, 1e-5);
  EXPECT_NEAR(diag[0].value_loss, diag[1].value_loss, 1e-5 * (1.0 + diag[0].value_loss));
  EXPECT_NEAR(diag[0].entropy, diag[1].entropy, 1e-6);
  PpoConfig bad;
  bad.shards = 0;
  EXPECT_FALSE(bad.validate().empty());
}

// The updater (windows, minibatches, two shards, the gradient clip, imitation beside the
// auxiliary term) teaches the recurrence to carry what an episode showed once: a sign on
// one vector input at its first step, regressed by the auxiliary head at every step.
// Rollouts store the hidden state each step started from, as the collector does.
TEST(PpoUpdate, LearnsABitShownOnlyAtTheFirstStep) {
  constexpr int P = nn::PolicyNet<float>::kPixels, H = nn::PolicyNet<float>::kHidden, L = 20;
  nn::PolicyNet<float> policy;
  DiagGaussian<float> head{3, -2.5f};
  nn::Mlp<float> critic{{5, 60, 17, 5, 1}, "critic"};
  nn::Dense<float> aux{H, kAuxTargets, nn::Activation::kLinear, "aux"};
  Rng rng(3);
  nn::init_policy(policy, rng);
  nn::init_mlp(critic, rng, 1.4142135623730951, 1.0);
  nn::init_orthogonal(aux.W, 1.0, rng);
  PpoConfig c;
  c.lr = 1e-3;
  c.epochs = 2;
  c.minibatches = 4;
  c.max_grad_norm = 1.0;
  c.shards = 2;
  PpoUpdater up(policy, head, critic, c, 7, &aux);
  UpdateTerms terms;
  terms.policy_gradient = 0.0;
  terms.imitation = 1.0;
  terms.aux = 0.5;
  std::vector<float> img(P), vec(pinpoint::flight::kVectorInputs), cr(5, 0.0f), h(H), act(3, 0.0f), teach(3, 0.0f),
      at(kAuxTargets);
  double first = 0.0, last = 0.0;
  for (int u = 0; u < 40; ++u) {
    RolloutStorage r(P, 5, H);
    for (int e = 0; e < 32; ++e) {
      const float s = rng.uniform() < 0.5 ? -1.0f : 1.0f;
      r.begin_episode();
      nn::Mat<float> hm = nn::Mat<float>::Zero(H, 1), keep = nn::Mat<float>::Ones(1, 1);
      for (int t = 0; t < L; ++t) {
        for (float& p : img) p = static_cast<float>(rng.normal());
        std::fill(vec.begin(), vec.end(), 0.0f);
        if (t == 0) vec[0] = s;
        std::fill(at.begin(), at.end(), 0.0f);
        at[9] = s;
        std::copy(hm.data(), hm.data() + H, h.begin());
        const nn::Mat<float> x = Eigen::Map<nn::Mat<float>>(img.data(), P, 1);
        const nn::Mat<float> v = Eigen::Map<nn::Mat<float>>(vec.data(), static_cast<Eigen::Index>(vec.size()), 1);
        policy.forward(x, v, hm, keep, 1, 1);
        hm = policy.hidden();
        r.add_step(StepRecord{img.data(), vec.data(), cr.data(), h.data(), act.data(), 0.0f, 0.0f, 0.0f, 0.0f,
                              teach.data(), at.data()});
      }
      r.end_episode(true, 0.0f);
    }
    const UpdateDiagnostics d = up.update(r, terms);
    if (u == 0) first = d.aux_loss;
    last = d.aux_loss;
  }
  std::printf("[ppo-memory] auxiliary loss: first update %.3f, 40th %.4f (a constant guess: about 1)\n", first, last);
  EXPECT_LT(last, 0.1) << "the recurrence did not learn what the first step showed";
}

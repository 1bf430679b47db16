// ground/train/collector: deterministic given the seed (and independent of the worker
// count), stored hidden states, the zero image without a camera, truncation of episodes
// cut by a simulation limit.
#include <gtest/gtest.h>

#include "ground/train/collector.hpp"
#include "ground/train/env_factory.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
void expect_same(const Collection& a, const Collection& b) {
  ASSERT_EQ(a.steps(), b.steps());
  ASSERT_EQ(a.storage.episodes(), b.storage.episodes());
  const int P = a.storage.pixels();
  for (long t = 0; t < a.steps(); ++t) {
    for (int i = 0; i < P; ++i) ASSERT_EQ(a.storage.image(t)[i], b.storage.image(t)[i]);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(a.storage.action(t)[i], b.storage.action(t)[i]);
    for (int i = 0; i < a.storage.hidden(); ++i) ASSERT_EQ(a.storage.h_prev(t)[i], b.storage.h_prev(t)[i]);
    ASSERT_EQ(a.storage.logp(t), b.storage.logp(t));
    ASSERT_EQ(a.storage.value(t), b.storage.value(t));
    ASSERT_EQ(a.storage.reward_shaping(t), b.storage.reward_shaping(t));
  }
  for (std::size_t e = 0; e < a.episodes.size(); ++e) {
    EXPECT_EQ(a.episodes[e].record.pos_err_m, b.episodes[e].record.pos_err_m);
    EXPECT_EQ(a.episodes[e].record.total_reward, b.episodes[e].record.total_reward);
  }
}
}  // namespace

TEST(Collector, DeterministicAndIndependentOfWorkerCount) {
  const Config world = test::tiny_world(2.0);
  const TrainConfig tc = test::tiny_train(Mode::kState);
  Agent agent(tc, 4);
  Collector one(world, flat_environment_factory(world), Mode::kState, 1);
  Collector two(world, flat_environment_factory(world), Mode::kState, 2);
  const Collection a = one.collect(agent, 9, 1, 0, 5);
  const Collection b = one.collect(agent, 9, 1, 0, 5);
  const Collection c = two.collect(agent, 9, 1, 0, 5);
  expect_same(a, b);
  expect_same(a, c);
  EXPECT_EQ(a.storage.episodes(), 5);
  EXPECT_EQ(a.raw_state.size(), static_cast<std::size_t>(a.steps() * kStateInputs));
  EXPECT_EQ(a.raw_critic.size(), static_cast<std::size_t>(a.steps() * kCriticInputs));
  // Another seed or other episode indices give other episodes.
  const Collection d = one.collect(agent, 10, 1, 0, 5);
  EXPECT_NE(a.episodes[0].record.scenario.r0_m, d.episodes[0].record.scenario.r0_m);
  const Collection e = one.collect(agent, 9, 1, 1, 5);
  EXPECT_EQ(a.episodes[1].record.scenario.r0_m, e.episodes[0].record.scenario.r0_m);
}

TEST(Collector, StoresTheHiddenStateEachStepStartedFrom) {
  const Config world = test::tiny_world(2.0);
  const TrainConfig tc = test::tiny_train(Mode::kState);
  Agent agent(tc, 4);
  Collector col(world, flat_environment_factory(world), Mode::kState, 1);
  const Collection c = col.collect(agent, 1, 1, 0, 2);
  const int H = c.storage.hidden();
  for (int e = 0; e < c.storage.episodes(); ++e) {
    const long s0 = c.storage.episode_start(e);
    for (int i = 0; i < H; ++i) ASSERT_EQ(c.storage.h_prev(s0)[i], 0.0f);
    // Recompute step by step from the stored inputs: h_prev(t+1) is the output of step t.
    StatePolicyNet<float> net = agent.state_policy;
    nn::Mat<float> x(kStateInputs, 1), v = nn::Mat<float>::Zero(2, 1), h = nn::Mat<float>::Zero(H, 1),
        keep = nn::Mat<float>::Ones(1, 1);
    for (int t = 0; t + 1 < c.storage.episode_length(e); ++t) {
      for (int i = 0; i < kStateInputs; ++i) x(i, 0) = c.storage.image(s0 + t)[i];
      net.forward(x, v, h, keep, 1, 1);
      h = net.hidden();
      for (int i = 0; i < H; ++i) ASSERT_EQ(c.storage.h_prev(s0 + t + 1)[i], h(i, 0));
    }
  }
}

// Image mode without a camera: the explicit zero image (normalised with the frozen
// statistics, so every pixel input is (0 - offset) * scale).
TEST(Collector, ImageModeWithoutCameraFeedsZeroImage) {
  Config world = test::tiny_world(1.0);
  world.camera.enabled = false;
  const TrainConfig tc = test::tiny_train(Mode::kImage);
  Agent agent(tc, 4);
  Collector col(world, flat_environment_factory(world), Mode::kImage, 1);
  const Collection c = col.collect(agent, 1, 1, 0, 1);
  ASSERT_GT(c.steps(), 0);
  for (float p : c.raw_pixels) ASSERT_EQ(p, 0.0f);
  const float u = (0.0f - agent.frozen().image.image_offset) * agent.frozen().image.image_scale;
  for (long t = 0; t < c.steps(); ++t) {
    for (int i = 0; i < kImagePixels; ++i) ASSERT_EQ(c.storage.image(t)[i], u);
  }
}

// Episodes cut by the time limit are truncations (bootstrapped with the critic's value of
// the state reached), not terminations; episodes that reach the ground terminate.
TEST(Collector, TimeLimitTruncatesAndBootstrapsWithTheCritic) {
  const Config world = test::tiny_world(2.0);  // every episode times out
  const TrainConfig tc = test::tiny_train(Mode::kState);
  Agent agent(tc, 4);
  Collector col(world, flat_environment_factory(world), Mode::kState, 1);
  const Collection c = col.collect(agent, 3, 1, 0, 3);
  ASSERT_EQ(c.storage.episodes(), 3);
  for (int e = 0; e < 3; ++e) {
    ASSERT_TRUE(c.episodes[static_cast<std::size_t>(e)].record.violations & kViolationTimeout);
    EXPECT_FALSE(c.storage.episode_terminated(e));
    EXPECT_NE(c.storage.episode_bootstrap(e), 0.0f);  // a critic value, not the terminal zero
  }
  // A descent that reaches the ground terminates.
  Config ground = test::tiny_world(200.0);
  ground.initial.r_min_m = Vec3(0, 0, 1);
  ground.initial.r_max_m = Vec3(1, 1, 2);
  ground.initial.v_min_mps = Vec3(0, 0, -5);
  ground.initial.v_max_mps = Vec3(0, 0, -4);
  Collector down(ground, flat_environment_factory(ground), Mode::kState, 1);
  const Collection d = down.collect(agent, 3, 1, 0, 2);
  for (int e = 0; e < d.storage.episodes(); ++e) {
    ASSERT_TRUE(d.episodes[static_cast<std::size_t>(e)].record.crossed);
    EXPECT_TRUE(d.storage.episode_terminated(e));
    EXPECT_EQ(d.storage.episode_bootstrap(e), 0.0f);
  }
}

TEST(Collector, RewardScaleScalesTheStoredRewardsOnly) {
  const Config world = test::tiny_world(2.0);
  const TrainConfig tc = test::tiny_train(Mode::kState);
  Agent agent(tc, 4);
  Collector unit(world, flat_environment_factory(world), Mode::kState, 1);
  Collector tenth(world, flat_environment_factory(world), Mode::kState, 1, 0.1);
  const Collection a = unit.collect(agent, 9, 1, 0, 2);
  const Collection b = tenth.collect(agent, 9, 1, 0, 2);
  ASSERT_EQ(a.steps(), b.steps());
  for (long t = 0; t < a.steps(); ++t) {
    EXPECT_FLOAT_EQ(b.storage.reward_shaping(t), 0.1f * a.storage.reward_shaping(t));
    EXPECT_EQ(a.storage.action(t)[0], b.storage.action(t)[0]);  // same flights
  }
  EXPECT_EQ(a.episodes[0].record.total_reward, b.episodes[0].record.total_reward);  // records unscaled
}

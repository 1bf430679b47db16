// ground/train/collector: deterministic given the seed (and independent of the worker
// count), stored hidden states, the zero image without a camera, truncation of episodes
// cut by a simulation limit.
#include <gtest/gtest.h>

#include <cmath>

#include "ground/train/collector.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/trainer.hpp"
#include "sim/zemzev.hpp"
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

namespace {
GuidanceFactory zemzev_teacher(const Config& world) {
  TrainConfig tc;
  tc.teacher = "zemzev";
  return Trainer::make_teacher(tc, world);
}
}  // namespace

// The teacher labels every step with its action on the true state; in imitation episodes
// it flies with the configured share, drawn per episode (deterministic, worker-count
// independent); the student's own forward pass runs either way.
TEST(Collector, TeacherLabelsEveryStepAndFliesItsShareOfEpisodes) {
  const Config world = test::tiny_world(2.0);
  const TrainConfig tc = test::tiny_train(Mode::kState);
  Agent agent(tc, 4);
  Collector one(world, flat_environment_factory(world), Mode::kState, 1);
  one.set_teacher(zemzev_teacher(world));
  ASSERT_TRUE(one.has_teacher());
  CollectOptions all;
  all.imitation = true;
  all.teacher_share = 1.0;
  const Collection t = one.collect(agent, 9, 1, 0, 3, all);
  EXPECT_EQ(t.teacher_episodes, 3);
  double label_norm = 0.0;
  for (long s = 0; s < t.steps(); ++s) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(t.storage.action(s)[i], t.storage.teacher(s)[i]);  // no noise: the teacher's action
      label_norm += std::abs(t.storage.teacher(s)[i]);
    }
  }
  EXPECT_GT(label_norm, 0.0);
  // The labels are the ZEM/ZEV command over Tmax: its first command from the start state.
  const Scenario sc = t.episodes[0].record.scenario;
  ZemZevGuidance z(zemzev_params(world));
  Observation o;
  o.truth.r_m = sc.r0_m;
  o.truth.v_mps = sc.v0_mps;
  o.truth.m_kg = world.vehicle.wet_mass_kg * sc.m0_scale;
  o.truth.gravity_mps2 = Vec3(0, 0, -world.world.gravity_mps2 * sc.g_scale);
  const Vec3 cmd = z.command_n(o);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t.storage.teacher(0)[i], cmd[i] / world.vehicle.tmax_n, 1e-6) << i;
  }

  // Share 0: the student's mean flies (as in a deterministic collection), still labelled.
  CollectOptions none = all;
  none.teacher_share = 0.0;
  const Collection s = one.collect(agent, 9, 1, 0, 3, none);
  const Collection det = one.collect(agent, 9, 1, 0, 3, true);
  EXPECT_EQ(s.teacher_episodes, 0);
  ASSERT_EQ(s.steps(), det.steps());
  for (long k = 0; k < s.steps(); ++k) {
    for (int i = 0; i < 3; ++i) ASSERT_EQ(s.storage.action(k)[i], det.storage.action(k)[i]);
  }
  EXPECT_NE(s.storage.teacher(0)[2], 0.0f);

  // Half: some of each, the same episodes whatever the worker count; noise is seeded.
  Collector two(world, flat_environment_factory(world), Mode::kState, 2);
  two.set_teacher(zemzev_teacher(world));
  CollectOptions half = all;
  half.teacher_share = 0.5;
  half.imitation_noise = 0.05;
  const Collection h1 = one.collect(agent, 9, 1, 0, 16, half);
  const Collection h2 = two.collect(agent, 9, 1, 0, 16, half);
  EXPECT_GT(h1.teacher_episodes, 0);
  EXPECT_LT(h1.teacher_episodes, 16);
  EXPECT_EQ(h1.teacher_episodes, h2.teacher_episodes);
  expect_same(h1, h2);
}

// Saturated, a label is the thrust the teacher's command delivers through the flight
// module's action_to_thrust (each axis within Tmax, then the norm), in units of Tmax; off,
// the command itself, however far beyond the engine it asks.
TEST(Collector, SaturatedLabelsAreTheThrustTheTeachersCommandDelivers) {
  struct Beyond final : Guidance {
    double tmax;
    explicit Beyond(double t) : tmax(t) {}
    void reset(const Scenario&) override {}
    Vec3 command_n(const Observation&) override { return Vec3(5.0 * tmax, 0.0, 0.5 * tmax); }
  };
  const Config world = test::tiny_world(2.0);
  const TrainConfig tc = test::tiny_train(Mode::kState);
  Agent agent(tc, 4);
  Collector c(world, flat_environment_factory(world), Mode::kState, 1);
  const double tmax = world.vehicle.tmax_n;
  c.set_teacher([tmax]() { return std::make_unique<Beyond>(tmax); });
  CollectOptions opt;
  opt.imitation = true;
  const Collection raw = c.collect(agent, 9, 1, 0, 1, opt);
  opt.saturate_labels = true;
  const Collection sat = c.collect(agent, 9, 1, 0, 1, opt);
  ASSERT_GT(sat.steps(), 1);
  const double n = std::sqrt(1.0 + 0.25);  // after the per-axis clamp: (1, 0, 0.5)
  for (long k = 0; k < sat.steps(); ++k) {
    ASSERT_EQ(raw.storage.teacher(k)[0], 5.0f);
    ASSERT_EQ(raw.storage.teacher(k)[2], 0.5f);
    ASSERT_NEAR(sat.storage.teacher(k)[0], 1.0 / n, 1e-6);
    ASSERT_EQ(sat.storage.teacher(k)[1], 0.0f);
    ASSERT_NEAR(sat.storage.teacher(k)[2], 0.5 / n, 1e-6);
  }
}

// The asymmetric critic's inputs: the paper's five, then the privileged state.
TEST(Collector, PrivilegedCriticSeesTheTrueStateAndTheEpisodesDispersions) {
  Config world = test::tiny_world(1.0);
  world.dispersion.failure_probability = 1.0;
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.critic = "privileged";
  Agent agent(tc, 4);
  EXPECT_EQ(agent.critic_inputs(), kCriticInputsMax);
  EXPECT_EQ(agent.critic.layers.front().in(), kCriticInputsMax);
  Collector col(world, flat_environment_factory(world), Mode::kState, 1);
  const Collection c = col.collect(agent, 3, 1, 0, 2);
  ASSERT_EQ(c.raw_critic.size(), static_cast<std::size_t>(c.steps() * kCriticInputsMax));
  EXPECT_EQ(c.storage.critic_inputs(), kCriticInputsMax);
  const Scenario& sc = c.episodes[0].record.scenario;
  const float* p = c.raw_critic.data() + kCriticInputs;  // step 0 of episode 0
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(p[i], static_cast<float>(sc.r0_m[i]));
    EXPECT_FLOAT_EQ(p[3 + i], static_cast<float>(sc.v0_mps[i]));
    EXPECT_EQ(p[9 + i], sc.failure_axis == i ? 1.0f : 0.0f);
  }
  EXPECT_FLOAT_EQ(p[7], static_cast<float>(sc.g_scale));
  EXPECT_FLOAT_EQ(p[8], static_cast<float>(sc.m0_scale));
  EXPECT_FLOAT_EQ(p[12], static_cast<float>(sc.failure_factor));
  EXPECT_EQ(p[13], 0.0f);
}

// With an auxiliary head the collection reports its errors per altitude band, over every
// step, and they are the head's errors against the stored targets.
TEST(Collector, AuxiliaryHeadErrorsPerAltitudeBand) {
  const Config world = test::tiny_world(2.0);
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.aux_coef = 1.0;
  Agent agent(tc, 4);
  ASSERT_TRUE(agent.has_aux());
  Collector col(world, flat_environment_factory(world), Mode::kState, 1);
  const Collection c = col.collect(agent, 3, 1, 0, 2);
  double n = 0.0;
  for (int k = 0; k < kAuxBins; ++k) n += c.aux.n[k];
  EXPECT_EQ(n, static_cast<double>(c.steps()));
  const int top = aux_band(c.episodes[0].record.scenario.r0_m.z());
  EXPECT_EQ(top, kAuxBands - 1);  // starts above 2000 m
  EXPECT_GT(c.aux.pos_rmse(top), 0.0);
  EXPECT_TRUE(std::isnan(c.aux.pos_rmse(0)));  // 2 s of flight never get near the target
  EXPECT_EQ(aux_band(0.0), 0);
  EXPECT_EQ(aux_band(99.9), 0);
  EXPECT_EQ(aux_band(100.0), 1);
  EXPECT_EQ(aux_band(1e6), kAuxBands - 1);
  EXPECT_EQ(aux_band(499.0), 1);
  EXPECT_EQ(aux_band(500.0), 2);
  EXPECT_EQ(aux_band(1999.0), 3);
  EXPECT_EQ(aux_band(2000.0), 4);
  EXPECT_EQ(aux_bin(-3.0), 0);
  EXPECT_EQ(aux_bin(250.0), 2);
  // A band's RMS pools its bins' squared errors.
  AuxBands a;
  a.add_step(150.0, 9.0, 1.0);
  a.add_step(450.0, 27.0, 1.0);
  EXPECT_DOUBLE_EQ(a.pos_rmse(1), std::sqrt(18.0));
  EXPECT_DOUBLE_EQ(a.bin_pos_rmse(4), std::sqrt(27.0));
  EXPECT_TRUE(std::isnan(a.pos_rmse(2)));
  // The stored targets are the scaled truth of each step.
  EXPECT_FLOAT_EQ(c.storage.aux_target(0)[0],
                  static_cast<float>(c.episodes[0].record.scenario.r0_m.x() / ppo::kAuxPosScaleM));
}

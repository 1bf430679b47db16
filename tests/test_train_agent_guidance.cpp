// ground/train/agent_guidance: a policy flown behind sim's Guidance interface (fly_episode,
// run_batch) reproduces the collector's deterministic episodes bit for bit - terminal
// record and every step's mean action - in state mode and in image mode (camera frames),
// with trivial and with non-trivial frozen statistics; reset() clears the GRU state, and
// one instance per worker thread gives the same bits as one thread.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "ground/train/agent_guidance.hpp"
#include "ground/train/collector.hpp"
#include "ground/train/env_factory.hpp"
#include "sim/monte_carlo.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {

// Records the mean action of every command.
class Recording final : public Guidance {
 public:
  explicit Recording(AgentGuidance& g) : g_(g) {}
  void reset(const Scenario& s) override { g_.reset(s); }
  Vec3 command_n(const Observation& obs) override {
    const Vec3 t = g_.command_n(obs);
    means.push_back({g_.last_action()[0], g_.last_action()[1], g_.last_action()[2]});
    frames += obs.camera.pixels.empty() ? 0 : 1;
    return t;
  }
  std::vector<std::array<float, 3>> means;
  int frames = 0;

 private:
  AgentGuidance& g_;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_record(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(a.scenario.id, b.scenario.id);
  EXPECT_EQ(a.crossed, b.crossed);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.violations, b.violations);
  EXPECT_EQ(a.steps, b.steps);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same_bits(a.r_f_m[i], b.r_f_m[i]));
    EXPECT_TRUE(same_bits(a.v_f_mps[i], b.v_f_mps[i]));
  }
  EXPECT_TRUE(same_bits(a.pos_err_m, b.pos_err_m));
  EXPECT_TRUE(same_bits(a.vel_err_mps, b.vel_err_mps));
  EXPECT_TRUE(same_bits(a.fuel_kg, b.fuel_kg));
  EXPECT_TRUE(same_bits(a.tf_s, b.tf_s));
  EXPECT_TRUE(same_bits(a.total_reward, b.total_reward));
}

// Flies episodes 0..count-1 of (seed, family) through fly_episode with AgentGuidance and
// compares them with the collector's deterministic rollout and recording.
void expect_reproduces_collector(const Config& world, const EnvironmentFactory& factory, const Agent& agent, int count,
                                 bool expect_frames) {
  const std::uint64_t seed = 11, family = 0x74657374ULL;
  Collector col(world, factory, agent.mode(), 1);
  const Collection c = col.collect(agent, seed, family, 0, count, true);
  const std::vector<RecordedEpisode> rec = col.record(agent, seed, family, 0, count);
  ASSERT_EQ(c.episodes.size(), static_cast<std::size_t>(count));
  ASSERT_EQ(rec.size(), static_cast<std::size_t>(count));

  const std::uint64_t base = derive_seed(seed, family);
  auto env = factory();
  AgentGuidance g(agent, world);
  Recording r(g);
  for (int e = 0; e < count; ++e) {
    const auto gi = static_cast<std::uint64_t>(e);
    Rng srng(derive_seed(derive_seed(base, kScenarioStream), gi));
    const Scenario sc = sample_scenario(world, srng, e);
    r.means.clear();
    r.frames = 0;
    const EpisodeRecord flown = fly_episode(*env, r, sc, derive_seed(derive_seed(base, kNoiseStream), gi));
    expect_same_record(flown, c.episodes[static_cast<std::size_t>(e)].record);
    const RecordedEpisode& re = rec[static_cast<std::size_t>(e)];
    ASSERT_EQ(r.means.size(), re.size()) << "episode " << e;
    for (std::size_t k = 0; k < re.size(); ++k) {
      for (int i = 0; i < 3; ++i)
        ASSERT_EQ(r.means[k][static_cast<std::size_t>(i)], re[k].mean[i]) << "episode " << e << " step " << k;
    }
    if (expect_frames) {
      EXPECT_EQ(r.frames, static_cast<int>(re.size()));
    }
  }
}

// Non-trivial frozen statistics: one stochastic rollout added to the running statistics.
void warm_statistics(Agent& agent, const Config& world, const EnvironmentFactory& factory) {
  Collector col(world, factory, agent.mode(), 1);
  const Collection c = col.collect(agent, 3, 1, 0, 2);
  agent.update_statistics(c.raw_pixels, c.raw_vec, c.raw_state, c.raw_critic);
}

}  // namespace

TEST(AgentGuidance, StateModeReproducesTheCollectorsDeterministicEpisodes) {
  const Config world = test::tiny_world(4.0);
  const EnvironmentFactory factory = flat_environment_factory(world);
  Agent agent(test::tiny_train(Mode::kState), 5);
  expect_reproduces_collector(world, factory, agent, 3, false);
  warm_statistics(agent, world, factory);
  EXPECT_NE(agent.frozen().state_offset[2], 0.0f);
  expect_reproduces_collector(world, factory, agent, 3, false);
}

TEST(AgentGuidance, ImageModeWithCameraFramesReproducesTheCollector) {
  const Config world = test::tiny_world(3.0);
  ASSERT_TRUE(world.camera.enabled);  // the default: image policies see frames
  const EnvironmentFactory factory = training_environment_factory(world, Mode::kImage);
  Agent agent(test::tiny_train(Mode::kImage), 6);
  expect_reproduces_collector(world, factory, agent, 2, true);
  warm_statistics(agent, world, factory);
  EXPECT_NE(agent.frozen().image.image_offset, 0.0f);
  expect_reproduces_collector(world, factory, agent, 2, true);
}

TEST(AgentGuidance, ResetClearsTheHiddenStateAndThreadsDoNotMatter) {
  const Config world = test::tiny_world(3.0);
  const EnvironmentFactory factory = flat_environment_factory(world);
  auto agent = std::make_shared<Agent>(test::tiny_train(Mode::kState), 7);
  const std::vector<Scenario> scenarios = sample_scenarios(world, 2, 4);
  const GuidanceFactory make = agent_guidance_factory(agent, world);
  BatchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const std::vector<EpisodeRecord> a = run_batch(scenarios, 9, factory, make, one);
  const std::vector<EpisodeRecord> b = run_batch(scenarios, 9, factory, make, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) expect_same_record(a[i], b[i]);
  // The same instance flying episode 0 again after others gives the same bits.
  auto env = factory();
  auto g = make();
  const EpisodeRecord first = fly_episode(*env, *g, scenarios[0], episode_noise_seed(9, scenarios[0].id));
  (void)fly_episode(*env, *g, scenarios[1], episode_noise_seed(9, scenarios[1].id));
  const EpisodeRecord again = fly_episode(*env, *g, scenarios[0], episode_noise_seed(9, scenarios[0].id));
  expect_same_record(first, again);
  expect_same_record(first, a[0]);
}

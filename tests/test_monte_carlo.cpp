#include "sim/monte_carlo.hpp"

#include <gtest/gtest.h>

#include "sim/results_io.hpp"
#include "sim/zemzev.hpp"

using namespace pinpoint;

namespace {
EnvironmentFactory env_factory(const Config& c) {
  auto surface = flat_surface(c);
  return [c, surface]() { return std::make_unique<Environment>(c, surface, default_sensors(c)); };
}
GuidanceFactory zemzev_factory(const Config& c) {
  return [c]() { return std::make_unique<ZemZevGuidance>(zemzev_params(c)); };
}
}  // namespace

TEST(MonteCarlo, BitIdenticalWhateverTheThreadCount) {
  Config c;
  c.altimeter.alt_sigma_m = 2.0;  // noise on, so the noise streams are exercised too
  const auto scenarios = sample_scenarios(c, 17, 24);
  BatchOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const auto a = run_batch(scenarios, 17, env_factory(c), zemzev_factory(c), one);
  const auto b = run_batch(scenarios, 17, env_factory(c), zemzev_factory(c), three);
  EXPECT_EQ(episodes_csv(a), episodes_csv(b));
}

TEST(MonteCarlo, SameSeedSameTrajectoryBits) {
  Config c;
  c.altimeter.vz_sigma_mps = 0.3;
  const auto s = sample_scenarios(c, 99, 3).back();
  auto e1 = env_factory(c)(), e2 = env_factory(c)();
  ZemZevGuidance g1(zemzev_params(c)), g2(zemzev_params(c));
  std::vector<TrajectoryRow> t1, t2;
  fly_episode(*e1, g1, s, episode_noise_seed(99, s.id), &t1);
  fly_episode(*e2, g2, s, episode_noise_seed(99, s.id), &t2);
  EXPECT_EQ(trajectory_csv(t1), trajectory_csv(t2));
  std::vector<TrajectoryRow> t3;
  fly_episode(*e1, g1, s, episode_noise_seed(100, s.id), &t3);
  EXPECT_NE(trajectory_csv(t1), trajectory_csv(t3));  // other noise draws
}

TEST(MonteCarlo, StatsAreMeanPopulationStdAndMax) {
  const Stats s = stats_of({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.max, 4);
}

TEST(MonteCarlo, ProgressIsReportedForEveryEpisode) {
  const Config c;
  const auto scenarios = sample_scenarios(c, 1, 6);
  size_t calls = 0, last = 0;
  BatchOptions o;
  o.threads = 2;
  o.progress = [&](size_t done, size_t total) {
    ++calls;
    last = done;
    EXPECT_EQ(total, 6u);
  };
  run_batch(scenarios, 1, env_factory(c), zemzev_factory(c), o);
  EXPECT_EQ(calls, 6u);
  EXPECT_EQ(last, 6u);
}

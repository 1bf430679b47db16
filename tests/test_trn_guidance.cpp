#include "nav/trn_guidance.hpp"

#include <gtest/gtest.h>
#include <cmath>

#include "sim/monte_carlo.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace pinpoint;

// The prior is the initial-condition box: its centre and uniform variance.
TEST(TrnGuidance, PriorIsTheInitialBox) {
  Config c;
  nav::Vec6 x;
  nav::Mat6 P;
  nav::initial_estimate(c, x, P);
  EXPECT_DOUBLE_EQ(x(0), 1750.0);
  EXPECT_DOUBLE_EQ(x(5), -25.0);
  EXPECT_DOUBLE_EQ(P(0, 0), 500.0 * 500.0 / 12.0);
  EXPECT_DOUBLE_EQ(P(4, 4), 60.0 * 60.0 / 12.0);
}

// Closed loop on the default world at 64 x 64: two dispersed episodes land near the
// target flying only the navigation estimate, every step is reported, the navigation
// error lands in the episode record, and a second flight repeats the first bit for bit.
TEST(TrnGuidance, LandsOnTheDefaultWorldAt64Px) {
  Config c;
  c.camera.size = 64;
  const auto world = make_world(c);
  const auto map = nav::reference_map_for(*world);
  auto env = environment_factory(world)();
  const std::vector<Scenario> sc = sample_scenarios(c, 1, 2);
  for (const Scenario& s : sc) {
    nav::TrnZemZevGuidance g(map, c);
    long steps = 0, fixes = 0;
    g.on_step = [&](const nav::NavStep& st) {
      ++steps;
      fixes += st.fix_accepted ? 1 : 0;
    };
    const EpisodeRecord r = fly_episode(*env, g, s, episode_noise_seed(1, s.id));
    EXPECT_TRUE(r.crossed) << s.id;
    EXPECT_EQ(steps, r.steps);
    EXPECT_GT(fixes, steps / 2);
    ASSERT_TRUE(std::isfinite(r.nav_pos_err_m));
    EXPECT_LT(r.nav_pos_err_m, 10.0) << s.id;
    EXPECT_LT(r.nav_vel_err_mps, 1.0) << s.id;
    EXPECT_LT(r.pos_err_m, 20.0) << s.id;
    nav::TrnZemZevGuidance again(map, c);
    const EpisodeRecord r2 = fly_episode(*env, again, s, episode_noise_seed(1, s.id));
    EXPECT_EQ(r2.pos_err_m, r.pos_err_m);
    EXPECT_EQ(r2.nav_pos_err_m, r.nav_pos_err_m);
  }
}

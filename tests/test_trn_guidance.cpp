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

// Closed loop on the default world at 64 x 64: two dispersed episodes land (inside the
// success box) flying only the navigation estimate, every step is reported, the navigation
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
    // Landed: inside the success box of the episode (5 m, 2 m/s; measured 0.80 m and
    // 0.22 m/s, 0.57 m and 0.14 m/s).
    EXPECT_LT(r.pos_err_m, c.episode.r_lim_m) << s.id;
    EXPECT_LT(r.vel_err_mps, c.episode.v_lim_mps) << s.id;
    nav::TrnZemZevGuidance again(map, c);
    const EpisodeRecord r2 = fly_episode(*env, again, s, episode_noise_seed(1, s.id));
    EXPECT_EQ(r2.pos_err_m, r.pos_err_m);
    EXPECT_EQ(r2.nav_pos_err_m, r.nav_pos_err_m);
  }
}

// Below nav.terminal_xy_m the horizontal command nulls the horizontal velocity against
// the target's and ignores the position.
TEST(TrnGuidance, TerminalHorizontalCommandNullsTheVelocityOnly) {
  const Eigen::Vector2d a = nav::terminal_xy_accel(Vec3(0.4, -0.2, -3.0), Vec3(0.0, 0.0, -1.0));
  EXPECT_DOUBLE_EQ(a.x(), -0.4 / nav::kTerminalXyTauS);
  EXPECT_DOUBLE_EQ(a.y(), 0.2 / nav::kTerminalXyTauS);
}

// The adaptive law is handed the estimate, the filter's mass and nominal gravity in place
// of the true state, and no frame.
TEST(TrnGuidance, EstimatedObservationCarriesTheEstimate) {
  Config c;
  nav::NavFilter f(nav::NavFilterParams::from(c));
  nav::Vec6 x;
  x << 1, 2, 3, 4, 5, 6;
  f.reset(x, nav::Mat6::Identity(), 1234.0);
  Observation o;
  o.t_s = 7.0;
  o.truth.r_m = Vec3(10, 20, 30);
  o.truth.gravity_mps2 = Vec3(0, 0, -1.7);
  o.camera.size = 16;
  o.camera.pixels.assign(256, 0.5f);
  const Observation e = nav::estimated_observation(o, f);
  EXPECT_EQ(e.t_s, 7.0);
  EXPECT_EQ(e.truth.r_m, Vec3(1, 2, 3));
  EXPECT_EQ(e.truth.v_mps, Vec3(4, 5, 6));
  EXPECT_EQ(e.truth.m_kg, 1234.0);
  EXPECT_EQ(e.truth.gravity_mps2, f.params().gravity_mps2);
  EXPECT_TRUE(e.camera.pixels.empty());
}

// trn-adaptive on the default world at 64 x 64: an episode lands near the target on the
// estimate, its failure identification stays off (every axis unknown, planned within
// the smallest failure's cap), and it repeats bit for bit.
TEST(TrnGuidance, AdaptiveLandsOnTheEstimateAt64Px) {
  Config c;
  c.camera.size = 64;
  const auto world = make_world(c);
  const auto map = nav::reference_map_for(*world);
  auto env = environment_factory(world)();
  const Scenario s = sample_scenarios(c, 1, 1)[0];
  nav::TrnAdaptiveGuidance g(map, c);
  long steps = 0;
  g.on_step = [&](const nav::NavStep&) { ++steps; };
  const EpisodeRecord r = fly_episode(*env, g, s, episode_noise_seed(1, s.id));
  EXPECT_TRUE(r.crossed);
  EXPECT_EQ(steps, r.steps);
  EXPECT_LT(r.pos_err_m, 5.0);
  EXPECT_LT(r.vel_err_mps, 2.0);
  ASSERT_TRUE(std::isfinite(r.nav_pos_err_m));
  EXPECT_LT(r.nav_pos_err_m, 5.0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(g.law().axis_state(i), AdaptiveGuidance::Axis::kUnknown) << i;
  EXPECT_GT(g.law().plans(), 0);
  nav::TrnAdaptiveGuidance again(map, c);
  const EpisodeRecord r2 = fly_episode(*env, again, s, episode_noise_seed(1, s.id));
  EXPECT_EQ(r2.pos_err_m, r.pos_err_m);
  EXPECT_EQ(r2.vel_err_mps, r.vel_err_mps);
}

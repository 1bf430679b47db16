#include "sim/environment.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"

using namespace pinpoint;

namespace {
Environment make_env(const Config& c) { return Environment(c, flat_surface(c), default_sensors(c)); }
Scenario scenario(Vec3 r, Vec3 v) {
  Scenario s;
  s.r0_m = r;
  s.v0_mps = v;
  return s;
}
}  // namespace

TEST(Environment, ResetPlacesTheLanderAndObserves) {
  const Config c;
  Environment env = make_env(c);
  Scenario s = scenario(Vec3(1800, 10, 2300), Vec3(-90, 0, -25));
  s.m0_scale = 1.02;
  s.g_scale = 0.97;
  const Observation& o = env.reset(s, 1);
  EXPECT_EQ(o.truth.r_m, s.r0_m);
  EXPECT_DOUBLE_EQ(o.truth.m_kg, 1530);
  EXPECT_DOUBLE_EQ(o.truth.gravity_mps2.z(), -1.62 * 0.97);
  EXPECT_DOUBLE_EQ(o.altimeter.altitude_m, 3300);
  EXPECT_FALSE(env.done());
}

TEST(Environment, FreeFallEndsAtTheInterpolatedCrossing) {
  Config c;
  c.episode.glide_slope_deg = 0;  // a vertical drop is outside no cone, but keep it simple
  Environment env = make_env(c);
  env.reset(scenario(Vec3(3, 4, 100), Vec3(0, 0, -10)), 1);
  int steps = 0;
  while (!env.done() && steps < 1000) {
    env.step(Vec3::Zero());
    ++steps;
  }
  ASSERT_TRUE(env.done());
  const EpisodeRecord& r = env.record();
  EXPECT_TRUE(r.crossed);
  // 100 - 10 t - 0.81 t^2 = 0
  const double t = (-10 + std::sqrt(100 + 4 * 0.81 * 100)) / (2 * 0.81);
  EXPECT_NEAR(r.tf_s, t, 1e-9);
  EXPECT_NEAR(r.v_f_mps.z(), -10 - 1.62 * t, 1e-9);
  EXPECT_NEAR(r.pos_err_m, 5.0, 1e-9);
  EXPECT_NEAR(r.vel_err_mps, std::abs(-10 - 1.62 * t + 1.0), 1e-9);
  EXPECT_EQ(r.fuel_kg, 0.0);
  EXPECT_FALSE(r.success);  // too fast
  EXPECT_EQ(r.steps, steps);
}

TEST(Environment, HoverBurnsFuelAtTheRocketRate) {
  Config c;
  Environment env = make_env(c);
  env.reset(scenario(Vec3(0, 0, 2000), Vec3::Zero()), 1);
  const Vec3 t(0, 0, 3000);
  const StepResult r = env.step(t);
  EXPECT_FALSE(r.done);
  EXPECT_NEAR(env.state().m_kg, 1500 - 3000 / (225 * 9.80665) * 0.2, 1e-9);
  EXPECT_EQ(r.info.thrust_n, t);
  EXPECT_NEAR(r.reward, r.info.reward_terms.velocity - 0.05 * 0.5 + 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(env.time_s(), 0.2);
}

TEST(Environment, PropellantExhaustionAborts) {
  Config c;
  c.vehicle.dry_mass_kg = 1499.0;  // one kilogram of propellant
  c.dispersion.mass_frac = 0.0;
  Environment env = make_env(c);
  env.reset(scenario(Vec3(0, 0, 2000), Vec3::Zero()), 1);
  int steps = 0;
  while (!env.done() && steps < 100) {
    env.step(Vec3(0, 0, 6000));
    ++steps;
  }
  const EpisodeRecord& r = env.record();
  EXPECT_TRUE(r.violations & kViolationFuelExhausted);
  EXPECT_FALSE(r.crossed);
  EXPECT_NEAR(r.fuel_kg, 1.0, 1e-9);
  EXPECT_NEAR(r.tf_s, 1.0 / (6000 / (225 * 9.80665)), 1e-9);
}

TEST(Environment, GlideSlopeViolationEndsTheEpisode) {
  Config c;
  c.episode.glide_slope_deg = 45;
  Environment env = make_env(c);
  env.reset(scenario(Vec3(1000, 0, 1100), Vec3(0, 0, -100)), 1);
  bool done = false;
  for (int i = 0; i < 20 && !done; ++i) done = env.step(Vec3::Zero()).done;
  EXPECT_TRUE(done);
  EXPECT_TRUE(env.record().violations & kViolationGlideSlope);
  EXPECT_FALSE(env.record().success);
  EXPECT_EQ(violation_names(env.record().violations), "glide_slope");
}

TEST(Environment, TimeoutAborts) {
  Config c;
  c.episode.max_time_s = 2.0;
  Environment env = make_env(c);
  env.reset(scenario(Vec3(0, 0, 2000), Vec3::Zero()), 1);
  int steps = 0;
  while (!env.done() && steps < 100) {
    env.step(Vec3(0, 0, 1500 * 1.62));
    ++steps;
  }
  EXPECT_EQ(steps, 10);
  EXPECT_TRUE(env.record().violations & kViolationTimeout);
}

TEST(Environment, SuccessfulSoftLandingGetsTheBonus) {
  Config c;
  Environment env = make_env(c);
  // Just above the target, descending at 1 m/s, hover thrust.
  env.reset(scenario(Vec3(1, 0, 0.1), Vec3(0, 0, -1)), 1);
  const StepResult r = env.step(Vec3(0, 0, 1500 * 1.62));
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(env.record().success);
  EXPECT_DOUBLE_EQ(r.info.reward_terms.terminal, 10.0);
}

TEST(Environment, TerminalShapingAtTheCrossingButNotAtATimeout) {
  Config c;
  c.episode.glide_slope_deg = 0;
  c.reward.terminal_pos_weight = 0.1;
  c.reward.terminal_vel_weight = 0.5;
  Environment env = make_env(c);
  env.reset(scenario(Vec3(3, 4, 100), Vec3(0, 0, -10)), 1);
  double terminal = 0.0;
  while (!env.done()) terminal = env.step(Vec3::Zero()).info.reward_terms.terminal;
  const EpisodeRecord& rec = env.record();
  ASSERT_TRUE(rec.crossed);
  EXPECT_NEAR(terminal, -(0.1 * rec.pos_err_m + 0.5 * rec.vel_err_mps), 1e-12);

  c.episode.max_time_s = 2.0;
  Environment timed = make_env(c);
  timed.reset(scenario(Vec3(0, 0, 2000), Vec3::Zero()), 1);
  while (!timed.done()) terminal = timed.step(Vec3(0, 0, 1500 * 1.62)).info.reward_terms.terminal;
  EXPECT_TRUE(timed.record().violations & kViolationTimeout);
  EXPECT_EQ(terminal, 0.0);  // a truncation: the trainer bootstraps it
}

TEST(Environment, FailedAxisLimitsDeliveredThrust) {
  Config c;
  Environment env = make_env(c);
  Scenario s = scenario(Vec3(0, 0, 2000), Vec3::Zero());
  s.failure_axis = 0;
  s.failure_factor = 0.5;
  env.reset(s, 1);
  const StepResult r = env.step(Vec3(5000, 0, 0));
  EXPECT_TRUE(r.info.saturated);
  EXPECT_DOUBLE_EQ(r.info.thrust_n.x(), 3000);
}

namespace {
// Ground that exists only for |x| <= 100 m, like a terrain model with edges.
class BoundedGround final : public Surface {
 public:
  double ground_z_m(double x, double) const override {
    if (std::abs(x) > 100.0)
      throw OutOfTerrainError("ground at x = " + std::to_string(x) + " m is outside the terrain");
    return -1000.0;
  }
};
}  // namespace

TEST(Environment, FlyingPastTheTerrainEndsTheEpisodeAsOffTerrain) {
  const Config c;
  Environment env(c, std::make_shared<BoundedGround>(), default_sensors(c));
  env.reset(scenario(Vec3(90, 0, 2000), Vec3(30, 0, 0)), 1);
  int steps = 0;
  while (!env.done() && steps < 100) {
    env.step(Vec3(0, 0, 1500 * 1.62));
    ++steps;
  }
  ASSERT_TRUE(env.done());
  EXPECT_TRUE(env.record().violations & kViolationOffTerrain);
  EXPECT_EQ(violation_names(env.record().violations), "off_terrain");
  EXPECT_FALSE(env.record().success);
  EXPECT_LE(steps, 3);
  // Starting off the terrain is a configuration error, not an outcome.
  EXPECT_THROW(env.reset(scenario(Vec3(500, 0, 2000), Vec3::Zero()), 1), OutOfTerrainError);
}

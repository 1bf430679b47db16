#include "sim/optimal/adaptive_guidance.hpp"

#include <gtest/gtest.h>

#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"

using namespace pinpoint;

namespace {
Scenario hard_vertical_failure() {
  Scenario s;
  s.r0_m = Vec3(1900, -200, 2450);
  s.v0_mps = Vec3(-95, 20, -28);
  s.failure_axis = 2;
  s.failure_factor = 0.55;
  return s;
}
}  // namespace

TEST(AdaptiveGuidance, FindsTheFailedAxisAndItsCap) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  AdaptiveGuidance g(adaptive_params(c));
  const Scenario s = hard_vertical_failure();
  fly_episode(env, g, s, 1);
  EXPECT_EQ(g.axis_state(2), AdaptiveGuidance::Axis::kFailed);
  EXPECT_NEAR(g.axis_cap_n(2), 0.55 * c.vehicle.tmax_n, 0.002 * c.vehicle.tmax_n);
  EXPECT_EQ(g.axis_state(0), AdaptiveGuidance::Axis::kHealthy);
  EXPECT_NE(g.axis_state(1), AdaptiveGuidance::Axis::kFailed);
}

TEST(AdaptiveGuidance, LandsAVerticalFailureThatZemZevMisses) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const Scenario s = hard_vertical_failure();
  ZemZevGuidance zz(zemzev_params(c));
  const EpisodeRecord base = fly_episode(env, zz, s, 1);
  EXPECT_FALSE(base.success) << "ZEM/ZEV landed it: not a hard case";
  AdaptiveGuidance g(adaptive_params(c));
  const EpisodeRecord r = fly_episode(env, g, s, 1);
  EXPECT_TRUE(r.success) << "pos " << r.pos_err_m << " m, vel " << r.vel_err_mps << " m/s";
  EXPECT_EQ(g.fallbacks(), 0);
  // Within a few per cent of the fuel optimum that knows the failure from the start.
  const OptimalTrajectory opt = solve_fuel_optimal(descent_problem(c, s));
  ASSERT_TRUE(opt.ok()) << opt.message;
  EXPECT_LT(r.fuel_kg, 1.05 * opt.fuel_kg) << "optimum " << opt.fuel_kg << " kg";
}

TEST(AdaptiveGuidance, WithoutAFailureFindsAllProbedAxesHealthyAndLands) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  AdaptiveGuidance g(adaptive_params(c));
  Scenario s;
  s.r0_m = Vec3(1600, 150, 2250);
  s.v0_mps = Vec3(-85, -15, -22);
  const EpisodeRecord r = fly_episode(env, g, s, 1);
  EXPECT_TRUE(r.success) << "pos " << r.pos_err_m << " m, vel " << r.vel_err_mps << " m/s";
  EXPECT_LT(r.pos_err_m, 0.5);
  EXPECT_LT(r.vel_err_mps, 0.2);
  EXPECT_EQ(g.axis_state(0), AdaptiveGuidance::Axis::kHealthy);
  EXPECT_EQ(g.axis_state(2), AdaptiveGuidance::Axis::kHealthy);
}

// Informed (the privileged teacher): told the failure at reset, it knows the failed axis
// and its exact cap before the first step, probes nothing (the first command is the
// plan's, not probe_factor x Tmax on the vertical axis) and lands the hard case.
TEST(AdaptiveGuidance, InformedKnowsTheFailureAtResetAndLands) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const AdaptiveParams p = adaptive_params(c, true);
  EXPECT_TRUE(p.informed);
  AdaptiveGuidance g(p);
  const Scenario s = hard_vertical_failure();
  g.reset(s);
  EXPECT_EQ(g.axis_state(2), AdaptiveGuidance::Axis::kFailed);
  EXPECT_DOUBLE_EQ(g.axis_cap_n(2), 0.55 * c.vehicle.tmax_n);
  EXPECT_EQ(g.axis_state(0), AdaptiveGuidance::Axis::kHealthy);
  EXPECT_EQ(g.axis_state(1), AdaptiveGuidance::Axis::kHealthy);
  const Observation& o = env.reset(s, 1);
  const Vec3 first = g.command_n(o);
  EXPECT_LE(std::abs(first.z()), 0.55 * c.vehicle.tmax_n * (1.0 + 1e-9)) << "a probe, or beyond the known cap";
  EXPECT_EQ(g.plans(), 1);
  AdaptiveGuidance f(p);
  const EpisodeRecord r = fly_episode(env, f, s, 1);
  EXPECT_TRUE(r.success) << r.pos_err_m << " m " << r.vel_err_mps << " m/s";
}

// Episode 185 of the 200 test episodes (seed 1): a vertical failure (factor 0.777) whose
// every plan within the tracking margin (0.95 x the identified cap) misses the target;
// flying the closest of them crossed at 4.1 m/s. A plan with the whole identified thrust
// reaches it, and lands.
TEST(AdaptiveGuidance, PlansWithTheWholeIdentifiedThrustWhenTheMarginCannotLand) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  Scenario s;
  s.id = 185;
  s.r0_m = Vec3(1807.93227985388, -44.652467783672265, 2330.1050873943673);
  s.v0_mps = Vec3(-95.86270442776502, 25.763008064900948, -27.360751219656734);
  s.g_scale = 0.9677137599987613;
  s.m0_scale = 0.9559472997054348;
  s.failure_axis = 2;
  s.failure_factor = 0.7773890997673706;
  AdaptiveGuidance g(adaptive_params(c));
  const EpisodeRecord r = fly_episode(env, g, s, 1);
  EXPECT_TRUE(r.success) << r.pos_err_m << " m " << r.vel_err_mps << " m/s";
  EXPECT_LT(r.vel_err_mps, 0.5);
}

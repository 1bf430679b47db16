#include "sim/reward.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pinpoint;

TEST(Reward, VelocityFieldAboveSwitchAltitude) {
  RewardParams p;
  const Vec3 r(300, 0, 405);  // r_hat = (300, 0, 400), |r_hat| = 500
  const Vec3 v(-30, 0, -42);  // v_hat = (-30, 0, -40), |v_hat| = 50
  const VelocityTarget vt = velocity_target(r, v, p);
  EXPECT_NEAR(vt.tgo_s, 10.0, 1e-12);
  const double mag = 100.0 * (1 - std::exp(-10.0 / 20.0));
  EXPECT_NEAR(vt.v_targ_mps.x(), -mag * 0.6, 1e-12);
  EXPECT_NEAR(vt.v_targ_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(vt.v_targ_mps.z(), -mag * 0.8, 1e-12);
}

TEST(Reward, VelocityFieldBelowSwitchAltitude) {
  RewardParams p;
  const Vec3 r(2, 1, 3);   // r_hat = (0, 0, 3)
  const Vec3 v(0, 0, -4);  // v_hat = (0, 0, -3) -> tgo = 1
  const VelocityTarget vt = velocity_target(r, v, p);
  EXPECT_NEAR(vt.tgo_s, 1.0, 1e-12);
  EXPECT_NEAR(vt.v_targ_mps.z(), -100.0 * (1 - std::exp(-1.0 / 100.0)), 1e-12);
  EXPECT_NEAR(vt.v_targ_mps.head<2>().norm(), 0.0, 1e-15);
}

TEST(Reward, HandComputedStep) {
  RewardParams p;
  const Vec3 r(300, 0, 405), v(-30, 0, -42);
  const double mag = 100.0 * (1 - std::exp(-0.5));
  const Vec3 vt(-0.6 * mag, 0, -0.8 * mag);
  const RewardTerms t = step_reward(r, v, Vec3(0, 3000, 4000), 6000, false, p);
  EXPECT_NEAR(t.velocity, -0.01 * (v - vt).norm(), 1e-12);
  EXPECT_NEAR(t.thrust, -0.05 * 5000.0 / 6000.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.constant, 0.01);
  EXPECT_DOUBLE_EQ(t.terminal, 0.0);
  const RewardTerms landed = step_reward(r, v, Vec3::Zero(), 6000, true, p);
  EXPECT_DOUBLE_EQ(landed.terminal, 10.0);
  EXPECT_NEAR(landed.total(), landed.velocity + 0.01 + 10.0, 1e-12);
}

TEST(Reward, LandingSuccessNeedsCrossingAndLimits) {
  EpisodeParams e;  // r_lim 5 m, v_lim 2 m/s
  EXPECT_TRUE(landing_success(Vec3(3, 3, 0), Vec3(0, 0, -1), true, e));
  EXPECT_FALSE(landing_success(Vec3(3, 3, 0), Vec3(0, 0, -1), false, e));
  EXPECT_FALSE(landing_success(Vec3(4, 4, 0), Vec3(0, 0, -1), true, e));
  EXPECT_FALSE(landing_success(Vec3(1, 0, 0), Vec3(0, 1.5, -1.5), true, e));
}

TEST(Reward, TerminalShapingIsOffByDefaultAndCapped) {
  RewardParams p;
  const Vec3 vt(0, 0, -1);
  EXPECT_EQ(terminal_shaping(Vec3(30, 40, 0), Vec3(3, 0, -5), vt, p), 0.0);  // the spec's reward
  p.terminal_pos_weight = 0.1;
  p.terminal_vel_weight = 0.5;
  // ||r|| = 50, ||v - v_target|| = 5.
  EXPECT_NEAR(terminal_shaping(Vec3(30, 40, 0), Vec3(3, 0, -5), vt, p), -(0.1 * 50 + 0.5 * 5), 1e-12);
  // Beyond the caps the penalty stops growing.
  EXPECT_NEAR(terminal_shaping(Vec3(3000, 0, 0), Vec3(0, 0, -501), vt, p), -(0.1 * 100 + 0.5 * 50), 1e-12);
}

#include "sim/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pinpoint;

namespace {
DynamicsParams moon() {
  DynamicsParams p;
  p.gravity_mps2 = Vec3(0, 0, -1.62);
  p.exhaust_velocity_mps = 225.0 * 9.80665;
  return p;
}
}  // namespace

TEST(Dynamics, BallisticArcMatchesClosedForm) {
  const DynamicsParams p = moon();
  State s{Vec3(100, -50, 2000), Vec3(-20, 5, 10), 1500};
  const double h = 0.05;
  const int n = 400;  // 20 s
  for (int i = 0; i < n; ++i) s = rk4_step(s, Vec3::Zero(), p, h);
  const double t = n * h;
  const Vec3 r = Vec3(100, -50, 2000) + Vec3(-20, 5, 10) * t + 0.5 * p.gravity_mps2 * t * t;
  EXPECT_NEAR((s.r_m - r).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.v_mps - (Vec3(-20, 5, 10) + p.gravity_mps2 * t)).norm(), 0.0, 1e-10);
  EXPECT_DOUBLE_EQ(s.m_kg, 1500.0);
}

TEST(Dynamics, ConstantThrustBurnMatchesRocketEquation) {
  DynamicsParams p = moon();
  p.gravity_mps2.setZero();
  const Vec3 thrust(0, 0, 5000);
  State s{Vec3::Zero(), Vec3::Zero(), 1500};
  const double h = 0.05;
  const int n = 600;  // 30 s
  for (int i = 0; i < n; ++i) s = rk4_step(s, thrust, p, h);
  const double t = n * h;
  const double ve = p.exhaust_velocity_mps;
  const double m = 1500 - 5000 / ve * t;
  EXPECT_NEAR(s.m_kg, m, 1e-9);
  // Tsiolkovsky: dv = ve ln(m0/m); position from the integral of it.
  EXPECT_NEAR(s.v_mps.z(), ve * std::log(1500 / m), 1e-7);
  const double mdot = 5000 / ve;
  const double z = ve * t - (ve * m / mdot) * std::log(1500 / m);  // integral of ve ln(m0/m(t))
  EXPECT_NEAR(s.r_m.z(), z, 1e-6);
}

TEST(Dynamics, SaturationKeepsDirectionAndCeiling) {
  EngineLimits lim{6000, 0, -1, 1.0};
  bool sat = false;
  const Vec3 t = saturate_thrust(Vec3(6000, 0, 8000), lim, &sat);
  EXPECT_TRUE(sat);
  EXPECT_NEAR(t.norm(), 6000, 1e-9);
  EXPECT_NEAR(t.x() / t.z(), 0.75, 1e-12);
  const Vec3 inside = saturate_thrust(Vec3(100, 200, 300), lim, &sat);
  EXPECT_FALSE(sat);
  EXPECT_EQ(inside, Vec3(100, 200, 300));
}

TEST(Dynamics, FailedAxisIsCappedThenNorm) {
  EngineLimits lim{6000, 0, 2, 0.5};
  bool sat = false;
  const Vec3 t = saturate_thrust(Vec3(1000, 0, 5000), lim, &sat);
  EXPECT_TRUE(sat);
  EXPECT_DOUBLE_EQ(t.z(), 3000.0);
  EXPECT_DOUBLE_EQ(t.x(), 1000.0);
  const Vec3 u = saturate_thrust(Vec3(8000, 0, -8000), lim, &sat);
  EXPECT_LE(std::abs(u.z()), 3000.0 + 1e-9);
  EXPECT_LE(u.norm(), 6000.0 + 1e-9);
}

TEST(Dynamics, MinimumThrustFloor) {
  EngineLimits lim{6000, 600, -1, 1.0};
  bool sat = false;
  EXPECT_NEAR(saturate_thrust(Vec3(0, 0, 100), lim, &sat).z(), 600, 1e-9);
  EXPECT_TRUE(sat);
  EXPECT_EQ(saturate_thrust(Vec3::Zero(), lim, &sat), Vec3(0, 0, 600));
}

TEST(Dynamics, NonFiniteCommandTurnsEngineOff) {
  EngineLimits lim{6000, 0, -1, 1.0};
  bool sat = false;
  EXPECT_EQ(saturate_thrust(Vec3(NAN, 0, 1), lim, &sat), Vec3::Zero());
  EXPECT_TRUE(sat);
}

TEST(Dynamics, InterpolatedCrossingOfAConstantAccelerationArcIsExact) {
  // Under constant acceleration the cubic Hermite reproduces the parabola exactly.
  const DynamicsParams p = moon();
  State a{Vec3(3, 4, 1.0), Vec3(1, -2, -5), 1400};
  const double h = 0.5;
  const State b = rk4_step(a, Vec3::Zero(), p, h);
  ASSERT_LT(b.r_m.z(), 0);
  const Crossing c = interpolate_crossing(a, b, h);
  // z(t) = 1 - 5 t - 0.81 t^2 = 0
  const double t = (-5 + std::sqrt(25 + 4 * 0.81)) / (2 * 0.81);
  EXPECT_NEAR(c.t_s, t, 1e-12);
  EXPECT_NEAR(c.state.r_m.x(), 3 + t, 1e-12);
  EXPECT_NEAR(c.state.r_m.y(), 4 - 2 * t, 1e-12);
  EXPECT_NEAR(c.state.v_mps.z(), -5 - 1.62 * t, 1e-12);
  EXPECT_EQ(c.state.r_m.z(), 0.0);
}

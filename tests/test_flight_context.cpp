// The network's context (flight/context.hpp): the acceleration residual reads what the
// nominal vehicle cannot explain, and nothing else.
#include <gtest/gtest.h>

#include <cmath>

#include "pinpoint/flight/context.hpp"

namespace fl = pinpoint::flight;

namespace {

constexpr fl::AccelModel kModel{1500.0f, 2206.5f, 1.62f, 6000.0f};
constexpr float kDt = fl::kAccelContextPeriodS;

// Flies `steps` periods of `command_z` on a vehicle of the model's nominal mass and
// gravity whose vertical axis delivers at most cap_n, as the altimeter would see it
// (no noise); returns the residual after the last step.
float fly(fl::AccelContext& s, float command_z, float cap_n, int steps) {
  float vz = -20.0f;
  float mass = kModel.wet_mass_kg;
  const float cmd[3] = {0.0f, 0.0f, command_z};
  const float zero[3] = {0.0f, 0.0f, 0.0f};
  float r = fl::accel_context_step(s, kModel, zero, true, vz);
  for (int k = 0; k < steps; ++k) {
    const float delivered = command_z < cap_n ? command_z : cap_n;
    vz += (delivered / mass - kModel.gravity_mps2) * kDt;
    mass -= command_z * kDt / kModel.exhaust_velocity_mps;  // the model burns the command
    r = fl::accel_context_step(s, kModel, cmd, true, vz);
  }
  return r;
}

}  // namespace

TEST(FlightContext, ResidualIsZeroWhenTheVehicleFliesAsModelled) {
  fl::AccelContext s{};
  fl::accel_context_reset(s, kModel);
  EXPECT_NEAR(fly(s, 4000.0f, 1e9f, 40), 0.0f, 1e-4f);
  EXPECT_LT(s.mass_kg, kModel.wet_mass_kg - 10.0f);  // 40 periods at 4 kN burn 14.5 kg
  EXPECT_NEAR(s.mass_kg, kModel.wet_mass_kg - 4000.0f * 40 * kDt / kModel.exhaust_velocity_mps, 1e-2f);
}

TEST(FlightContext, ASaturatedFailedAxisReadsMinusOneMinusF) {
  for (const float f : {0.5f, 0.7f, 0.9f}) {
    fl::AccelContext s{};
    fl::accel_context_reset(s, kModel);
    // Full thrust on an axis capped at f Tmax: (delivered - commanded) / Tmax = -(1 - f).
    EXPECT_NEAR(fly(s, kModel.tmax_n, f * kModel.tmax_n, 30), -(1.0f - f), 2e-3f) << f;
    // The low-pass reaches 83 % of it within the five periods of a 1 s probe.
    fl::AccelContext p{};
    fl::accel_context_reset(p, kModel);
    const float r5 = fly(p, kModel.tmax_n, f * kModel.tmax_n, 5);
    EXPECT_NEAR(r5, -(1.0f - f) * (1.0f - std::pow(1.0f - fl::kAccelContextAlpha, 5.0f)), 2e-3f) << f;
    // Below the cap the failure does not show.
    fl::AccelContext q{};
    fl::accel_context_reset(q, kModel);
    EXPECT_NEAR(fly(q, 0.4f * kModel.tmax_n, f * kModel.tmax_n, 30), 0.0f, 1e-4f) << f;
  }
}

TEST(FlightContext, FirstStepAndInvalidSamplesHoldTheResidual) {
  fl::AccelContext s{};
  fl::accel_context_reset(s, kModel);
  const float cmd[3] = {0.0f, 0.0f, 6000.0f};
  // No previous sample: nothing to difference.
  EXPECT_EQ(fl::accel_context_step(s, kModel, cmd, true, -20.0f), 0.0f);
  // Full thrust predicts +2.38 m/s^2; -1 m/s^2 was measured: (-1 - 2.38) / 4 = -0.845 of
  // full scale, of which the low-pass passes alpha.
  const float r1 = fl::accel_context_step(s, kModel, cmd, true, -20.2f);
  EXPECT_NEAR(r1, fl::kAccelContextAlpha * -0.845f, 1e-4f);
  // An invalid sample holds it, and the next valid one is not differenced across the gap.
  EXPECT_EQ(fl::accel_context_step(s, kModel, cmd, false, 1.0e6f), r1);
  EXPECT_EQ(fl::accel_context_step(s, kModel, cmd, true, 500.0f), r1);
  // A jump beyond full scale is clamped to -1 before the low-pass.
  const float r2 = fl::accel_context_step(s, kModel, cmd, true, -500.0f);
  EXPECT_FLOAT_EQ(r2, r1 + fl::kAccelContextAlpha * (-1.0f - r1));
}

TEST(FlightContext, PolicyContextScalesTheCommandAndPassesTheRest) {
  const float cmd[3] = {600.0f, -3000.0f, 6000.0f};
  const float sun[3] = {0.6f, 0.0f, 0.8f};
  const fl::PolicyContext c = fl::policy_context(cmd, 6000.0f, sun, -0.25f);
  EXPECT_FLOAT_EQ(c.prev_command[0], 0.1f);
  EXPECT_FLOAT_EQ(c.prev_command[1], -0.5f);
  EXPECT_FLOAT_EQ(c.prev_command[2], 1.0f);
  EXPECT_EQ(c.sun_dir[2], 0.8f);
  EXPECT_EQ(c.accel_residual, -0.25f);
}

TEST(FlightContext, SqrtNewtonMatchesTheLibrary) {
  for (const double x : {0.0, 1e-12, 0.25, 2.0, 3.6e7, 1e30}) {
    EXPECT_NEAR(fl::sqrt_newton(x), std::sqrt(x), 1e-12 * std::sqrt(x) + 1e-300) << x;
  }
}

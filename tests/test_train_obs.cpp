// ground/train/obs_adapter: state-mode policy inputs, critic inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "ground/train/obs_adapter.hpp"
#include "sample_observations.hpp"
#include "sim/reward.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

using pinpoint::test::sample_obs;

TEST(ObsAdapter, StateInputsAreTheTruth) {
  const Observation o = sample_obs(false);
  float s[kStateInputs];
  state_inputs(o, s);
  EXPECT_EQ(s[0], 1600.5f);
  EXPECT_EQ(s[2], 2300.125f);
  EXPECT_EQ(s[3], -90.0f);
  EXPECT_EQ(s[6], 1490.5f);
  // The logarithmic copies: sign(x) ln(1 + |x|).
  EXPECT_FLOAT_EQ(s[7], static_cast<float>(std::log1p(1600.5)));
  EXPECT_FLOAT_EQ(s[9], static_cast<float>(std::log1p(2300.125)));
  EXPECT_FLOAT_EQ(s[10], static_cast<float>(-std::log1p(90.0)));
  Observation near = o;
  near.truth.r_m = Vec3(0.5, -1.0, 0.0);
  state_inputs(near, s);
  EXPECT_FLOAT_EQ(s[7], static_cast<float>(std::log1p(0.5)));
  EXPECT_FLOAT_EQ(s[8], static_cast<float>(-std::log(2.0)));
  EXPECT_EQ(s[9], 0.0f);
}

TEST(ObsAdapter, CriticInputsAreVelocityErrorTgoAltitude) {
  const Observation o = sample_obs(false);
  const RewardParams p;
  float c[kCriticInputs];
  critic_inputs(o, p, c);
  const VelocityTarget vt = velocity_target(o.truth.r_m, o.truth.v_mps, p);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c[i], static_cast<float>(o.truth.v_mps[i] - vt.v_targ_mps[i]));
  EXPECT_EQ(c[3], static_cast<float>(vt.tgo_s));
  EXPECT_EQ(c[4], 2300.125f);
  // v_hat = 0: tgo is infinite and capped.
  Observation h = o;
  h.truth.v_mps = Vec3(0.0, 0.0, -2.0);
  critic_inputs(h, p, c);
  EXPECT_EQ(c[3], static_cast<float>(kTgoCapS));
}

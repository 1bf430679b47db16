#include "sim/altimeter.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pinpoint;

TEST(Altimeter, NoiselessMeasuresHeightAboveGround) {
  RadarAltimeter alt(AltimeterParams{});
  FlatSurface ground(-1000);
  State s{Vec3(10, 20, 2300), Vec3(-1, 2, -25), 1500};
  Rng rng(1);
  Observation obs;
  alt.measure({s, 0.0, ground}, rng, obs);
  EXPECT_DOUBLE_EQ(obs.altimeter.altitude_m, 3300);
  EXPECT_DOUBLE_EQ(obs.altimeter.vz_mps, -25);
  EXPECT_TRUE(obs.altimeter.valid);
}

TEST(Altimeter, NoiseHasTheConfiguredSigma) {
  AltimeterParams p;
  p.alt_sigma_m = 3.0;
  p.alt_sigma_frac = 0.001;  // 3.3 m at 3300 m -> total sigma hypot(3, 3.3)
  p.vz_sigma_mps = 0.5;
  RadarAltimeter alt(p);
  FlatSurface ground(-1000);
  State s{Vec3(0, 0, 2300), Vec3(0, 0, -25), 1500};
  Rng rng(2);
  double sa = 0, sa2 = 0, sv2 = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    Observation obs;
    alt.measure({s, 0.0, ground}, rng, obs);
    sa += obs.altimeter.altitude_m - 3300;
    sa2 += std::pow(obs.altimeter.altitude_m - 3300, 2);
    sv2 += std::pow(obs.altimeter.vz_mps + 25, 2);
  }
  EXPECT_NEAR(sa / n, 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(sa2 / n), std::hypot(3.0, 3.3), 0.08);
  EXPECT_NEAR(std::sqrt(sv2 / n), 0.5, 0.01);
}

TEST(Altimeter, InvalidBeyondRangeOrBelowGround) {
  AltimeterParams p;
  p.max_range_m = 3000;
  RadarAltimeter alt(p);
  FlatSurface ground(-1000);
  Rng rng(1);
  Observation obs;
  alt.measure({State{Vec3(0, 0, 2300), Vec3::Zero(), 1}, 0.0, ground}, rng, obs);
  EXPECT_FALSE(obs.altimeter.valid);
  alt.measure({State{Vec3(0, 0, -1001), Vec3::Zero(), 1}, 0.0, ground}, rng, obs);
  EXPECT_FALSE(obs.altimeter.valid);
}

TEST(Altimeter, ScaleFactorBiasMultipliesTheAltitude) {
  AltimeterParams p;
  p.bias_frac = 0.01;
  RadarAltimeter alt(p);
  FlatSurface ground(-1000);
  State s{Vec3(10, 20, 2300), Vec3(-1, 2, -25), 1500};
  Rng rng(1);
  alt.reset(rng);
  Observation obs;
  alt.measure({s, 0.0, ground}, rng, obs);
  EXPECT_DOUBLE_EQ(obs.altimeter.altitude_m, 3300 * 1.01);
}

TEST(Altimeter, EnvelopeBiasIsDrawnOncePerEpisodeAndOnlyWhenAsked) {
  EnvelopeParams env;
  env.altimeter_bias_frac_sigma = 0.01;
  env.altimeter_bias_m_sigma = 2.0;
  RadarAltimeter alt(AltimeterParams{}, env);
  FlatSurface ground(-1000);
  Rng rng(7);
  alt.reset(rng);
  const double scale = alt.episode_scale(), offset = alt.episode_offset_m();
  EXPECT_NE(scale, 1.0);
  EXPECT_NE(offset, 0.0);
  for (double z : {2300.0, 800.0, 10.0}) {
    Observation obs;
    alt.measure({State{Vec3(0, 0, z), Vec3(0, 0, -10), 1500}, 0.0, ground}, rng, obs);
    EXPECT_DOUBLE_EQ(obs.altimeter.altitude_m, (z + 1000) * scale + offset);  // no white noise configured
  }
  // Without the envelope, reset() leaves the stream alone.
  RadarAltimeter plain(AltimeterParams{});
  Rng a(3), b(3);
  plain.reset(a);
  EXPECT_EQ(a.normal(), b.normal());
}

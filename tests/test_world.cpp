// The assembled world: terrain under the altimeter, camera frames in the observation,
// the same bits for the same seed.
#include "sim/world.hpp"

#include <gtest/gtest.h>

#include "sim/zemzev.hpp"
#include "small_world_config.hpp"

using namespace pinpoint;

namespace {
// The small world of the tests, with a noisy altimeter.
Config small_config() {
  Config c = test_support::small_world_config();
  c.altimeter.alt_sigma_m = 1.0;
  return c;
}
}  // namespace

TEST(World, AltimeterMeasuresAgainstTheTerrainAndTheCameraDeliversFrames) {
  Config c = small_config();
  c.altimeter.alt_sigma_m = 0.0;
  const auto world = make_world(c);
  ASSERT_TRUE(world->renderer);
  EXPECT_NE(world->describe().find("camera fast 16x16"), std::string::npos) << world->describe();
  auto env = environment_factory(world)();
  Scenario s = sample_scenarios(c, 3, 1)[0];
  const Observation& o = env->reset(s, 1);
  const double ground = world->terrain->ground_z_m(s.r0_m.x(), s.r0_m.y());
  EXPECT_NEAR(o.altimeter.altitude_m, s.r0_m.z() - ground, 1e-6);
  EXPECT_NE(ground, -100.0);  // real relief, not the flat plane
  EXPECT_EQ(o.camera.size, 16);
  ASSERT_EQ(o.camera.pixels.size(), 256u);
  float lo = 1, hi = 0;
  for (float p : o.camera.pixels) {
    lo = std::min(lo, p);
    hi = std::max(hi, p);
  }
  EXPECT_GE(lo, 0.0f);
  EXPECT_LE(hi, 1.0f);
  EXPECT_GT(hi - lo, 0.01f);  // a textured image, not a blank one
}

TEST(World, CameraCanBeTurnedOff) {
  Config c = small_config();
  c.camera.enabled = false;
  const auto world = make_world(c);
  EXPECT_FALSE(world->renderer);
  auto env = environment_factory(world)();
  EXPECT_EQ(env->reset(sample_scenarios(c, 3, 1)[0], 1).camera.size, 0);
}

TEST(World, SameSeedSameBitsAcrossEnvironments) {
  const Config c = small_config();
  const auto world = make_world(c);
  const auto scenarios = sample_scenarios(c, 9, 4);
  const auto make_guidance = [&c]() { return std::make_unique<ZemZevGuidance>(zemzev_params(c)); };
  BatchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = run_batch(scenarios, 9, environment_factory(world), make_guidance, one);
  const auto b = run_batch(scenarios, 9, environment_factory(world), make_guidance, two);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pos_err_m, b[i].pos_err_m);
    EXPECT_EQ(a[i].vel_err_mps, b[i].vel_err_mps);
    EXPECT_EQ(a[i].fuel_kg, b[i].fuel_kg);
  }
}

TEST(World, ViewKeyFollowsTheSunGridNotTheFieldsItReads) {
  const Config base = test_support::small_world_config();
  const std::string key = view_key(base);
  auto key_with = [&base](auto change) {
    Config c = base;
    change(c);
    return view_key(c);
  };
  EXPECT_EQ(key, key_with([](Config& c) { c.altimeter.bias_frac = 0.01; }));  // not seen by the renderers
  // Steps of a sun range of zero width draw one sun either way: the same frames.
  EXPECT_EQ(key, key_with([](Config& c) { c.envelope.sun_elevation_steps = 9; }));
  EXPECT_NE(key, key_with([](Config& c) { c.envelope.sun_elevation_below_deg = 5.0; }));
  EXPECT_NE(key, key_with([](Config& c) { c.camera.exposure = 0.45; }));
  EXPECT_NE(key, key_with([](Config& c) { c.terrain.post_m = 2.0; }));
}

// The run's world cache: one world per configuration while anyone holds it, the terrain
// shared across cameras and suns over the same ground, nothing shared between caches.
#include "app/world_cache.hpp"

#include <gtest/gtest.h>

#include "small_world_config.hpp"

using namespace pinpoint;

namespace {
Config small_config() { return test_support::small_world_config(); }
}  // namespace

TEST(WorldCache, OneWorldPerConfigurationWhileHeld) {
  WorldCache cache;
  const Config c = small_config();
  const std::shared_ptr<const World> a = cache.world(c);
  EXPECT_EQ(cache.world(c).get(), a.get());
  Config other = c;
  other.altimeter.alt_sigma_m = 2.0;  // another world over the same ground
  const std::shared_ptr<const World> b = cache.world(other);
  EXPECT_NE(b.get(), a.get());
  EXPECT_EQ(b->terrain.get(), a->terrain.get());
  EXPECT_EQ(b->config.altimeter.alt_sigma_m, 2.0);
}

TEST(WorldCache, ReleasedWorldsAreBuiltAgain) {
  WorldCache cache;
  const Config c = small_config();
  std::weak_ptr<const World> first = cache.world(c);
  EXPECT_TRUE(first.expired());  // the cache does not keep a world alive
  const std::shared_ptr<const World> again = cache.world(c);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->terrain->field().rows, make_world(c)->terrain->field().rows);
}

TEST(WorldCache, CachesShareNothing) {
  WorldCache one, two;
  const Config c = small_config();
  const std::shared_ptr<const World> a = one.world(c), b = two.world(c);
  EXPECT_NE(a.get(), b.get());
  EXPECT_NE(a->terrain.get(), b->terrain.get());
}

TEST(WorldCache, AnotherTerrainIsAnotherGround) {
  WorldCache cache;
  const Config c = small_config();
  Config moved = c;
  moved.terrain.seed = 2;
  const std::shared_ptr<const World> a = cache.world(c), b = cache.world(moved);
  EXPECT_NE(a->terrain.get(), b->terrain.get());
}

// Two training envelopes that differ in the altimeter only (validation worlds of two
// recipes): one set of radiance maps. Another sun is another set.
TEST(WorldCache, AnotherAltimeterSharesTheRenderersAnotherSunDoesNot) {
  WorldCache cache;
  Config c = small_config();
  c.envelope.sun_elevation_above_deg = 10.0;
  c.envelope.sun_elevation_steps = 2;
  Config other = c;
  other.envelope.altimeter_bias_frac_sigma = 0.01;
  const std::shared_ptr<const World> a = cache.world(c), b = cache.world(other);
  ASSERT_NE(a.get(), b.get());
  ASSERT_TRUE(a->renderer);
  ASSERT_EQ(a->suns.size(), 2u);
  ASSERT_EQ(b->suns.size(), 2u);
  EXPECT_EQ(b->renderer.get(), a->renderer.get());
  for (size_t i = 0; i < a->suns.size(); ++i) EXPECT_EQ(b->suns[i].renderer.get(), a->suns[i].renderer.get());
  EXPECT_EQ(b->config.envelope.altimeter_bias_frac_sigma, 0.01);
  EXPECT_EQ(b->render_setup.radiance_map_s, 0.0);
  Config sun = c;
  sun.camera.sun_elevation_deg = 20.0;
  const std::shared_ptr<const World> d = cache.world(sun);
  EXPECT_EQ(d->terrain.get(), a->terrain.get());
  EXPECT_NE(d->renderer.get(), a->renderer.get());
  EXPECT_NE(d->suns[0].renderer.get(), a->suns[0].renderer.get());
}

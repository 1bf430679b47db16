#include "sim/terrain/terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.hpp"
#include "sim/terrain/procedural.hpp"

using namespace pinpoint;

namespace {
TerrainParams small_params() {
  TerrainParams p;
  p.crater_max_diameter_m = 150.0;
  return p;
}
const Extent kSmall{-200.0, 200.0, -150.0, 150.0};
}  // namespace

TEST(Procedural, SameSeedSameBitsOtherSeedOtherTerrain) {
  const HeightField a = generate_lunar_terrain(small_params(), kSmall, -1000.0);
  const HeightField b = generate_lunar_terrain(small_params(), kSmall, -1000.0);
  EXPECT_EQ(a.z_m, b.z_m);
  EXPECT_EQ(a.albedo, b.albedo);
  TerrainParams p = small_params();
  p.seed = 2;
  const HeightField c = generate_lunar_terrain(p, kSmall, -1000.0);
  EXPECT_NE(a.z_m, c.z_m);
}

TEST(Procedural, GridCoversTheExtentAtTheConfiguredPosts) {
  const HeightField f = generate_lunar_terrain(small_params(), kSmall, -1000.0);
  EXPECT_DOUBLE_EQ(f.post_m, 2.0);
  EXPECT_EQ(f.cols, 201);
  EXPECT_EQ(f.rows, 151);
  EXPECT_DOUBLE_EQ(f.x0_m, -200.0);
  EXPECT_GE(f.x_max_m(), 200.0);
  EXPECT_GE(f.y_max_m(), 150.0);
  EXPECT_NEAR(height_stats(f).mean_m, -1000.0, 1e-3);
}

TEST(Procedural, ReliefLooksLunar) {
  // Slopes at the 2 m baseline: a mean of a few degrees, a tail of steep crater walls.
  const HeightField f = generate_lunar_terrain(small_params(), kSmall, -1000.0);
  double sum = 0.0, steep = 0.0;
  int n = 0;
  for (int i = 0; i + 1 < f.rows; ++i) {
    for (int j = 0; j + 1 < f.cols; ++j) {
      const double gx = (f.at(i, j + 1) - f.at(i, j)) / f.post_m, gy = (f.at(i + 1, j) - f.at(i, j)) / f.post_m;
      const double s = std::atan(std::hypot(gx, gy)) * 180.0 / M_PI;
      sum += s;
      steep += s > 20.0 ? 1.0 : 0.0;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_GT(mean, 2.0);
  EXPECT_LT(mean, 15.0);
  EXPECT_GT(steep / n, 1e-3);  // fresh crater walls
  EXPECT_LT(steep / n, 0.15);
  const HeightStats s = height_stats(f);
  EXPECT_GT(s.max_m - s.min_m, 10.0);
}

TEST(Procedural, DefaultExtentHoldsEveryFootprintOfTheInitialBox) {
  const Config c;
  const Extent e = required_extent(c);
  const double half = 0.5 * 36.0 / 50.0 * (2500.0 + 1000.0 + 100.0);
  EXPECT_DOUBLE_EQ(e.x_max_m, 2000.0 + half + c.terrain.margin_m);
  EXPECT_DOUBLE_EQ(e.x_min_m, 0.0 - half - c.terrain.margin_m);
  EXPECT_DOUBLE_EQ(e.y_min_m, -250.0 - half - c.terrain.margin_m);
  EXPECT_DOUBLE_EQ(e.y_max_m, 250.0 + half + c.terrain.margin_m);
}

TEST(Terrain, GroundZFromEmbreeMatchesTheTriangulatedHeightField) {
  const Terrain t(generate_lunar_terrain(small_params(), kSmall, -1000.0));
  Rng rng(3);
  for (int k = 0; k < 2000; ++k) {
    const double x = rng.uniform(-199.9, 199.9), y = rng.uniform(-149.9, 149.9);
    ASSERT_NEAR(t.ground_z_m(x, y), t.field().height_at(x, y), 2e-3) << "at " << x << ", " << y;
  }
  // Exactly on posts the ray sees the post height.
  EXPECT_NEAR(t.ground_z_m(-100.0, 20.0), t.field().at(85, 50), 2e-3);
}

TEST(Terrain, OutsideTheTerrainIsAClearError) {
  const Terrain t(generate_lunar_terrain(small_params(), kSmall, -1000.0));
  try {
    t.ground_z_m(500.0, 0.0);
    FAIL() << "no error";
  } catch (const OutOfTerrainError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the terrain"), std::string::npos) << e.what();
  }
}

TEST(Terrain, AltimeterMeasuresAgainstTheTerrain) {
  auto t = std::make_shared<const Terrain>(generate_lunar_terrain(small_params(), kSmall, -1000.0));
  const double g = t->ground_z_m(10.0, -20.0);
  EXPECT_GT(std::abs(g + 1000.0), 1e-4);  // not the flat ground
  EXPECT_NEAR(g, t->field().height_at(10.0, -20.0), 2e-3);
}

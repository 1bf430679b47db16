#include "sim/terrain/embree_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.hpp"
#include "sim/terrain/procedural.hpp"

using namespace pinpoint;

namespace {
// The plane z = a x + b y + c sampled on posts (a plane is exact on any triangulation).
HeightField plane(int rows, int cols, double post, double a, double b, double c) {
  HeightField f;
  f.rows = rows;
  f.cols = cols;
  f.post_m = post;
  f.x0_m = -0.5 * (cols - 1) * post;
  f.y0_m = -0.5 * (rows - 1) * post;
  f.z_m.resize(static_cast<size_t>(rows) * cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      f.z_m[f.index(i, j)] = static_cast<float>(a * (f.x0_m + j * post) + b * (f.y0_m + i * post) + c);
  return f;
}
}  // namespace

TEST(EmbreeScene, RayHitsATiltedPlaneAtTheKnownDistance) {
  const double a = 0.1, b = -0.05, c = -1000.0;
  const EmbreeScene scene(plane(101, 121, 2.0, a, b, c));
  const Vec3 n_true = Vec3(-a, -b, 1.0).normalized();
  Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    const Vec3 o(rng.uniform(-50, 50), rng.uniform(-40, 40), rng.uniform(-950, -800));
    const Vec3 d = Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), -1.0).normalized();
    // o + t d on the plane: o.z + t d.z = a (o.x + t d.x) + b (o.y + t d.y) + c
    const double t = (a * o.x() + b * o.y() + c - o.z()) / (d.z() - a * d.x() - b * d.y());
    const RayHit h = scene.intersect(o, d, 0.0, 1e6);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t_m, t, 2e-3 * t / 1000.0 + 2e-3);
    EXPECT_NEAR(h.normal.dot(n_true), 1.0, 1e-6);
  }
  // Pointing away from the plane: no hit; segment too short: no hit.
  EXPECT_FALSE(scene.intersect(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.0, 1e6).hit);
  EXPECT_FALSE(scene.intersect(Vec3(0, 0, 0), Vec3(0, 0, -1), 0.0, 900.0).hit);
  EXPECT_TRUE(scene.occluded(Vec3(0, 0, 0), Vec3(0, 0, -1), 0.0, 1001.0));
  EXPECT_FALSE(scene.occluded(Vec3(0, 0, 0), Vec3(0, 0, -1), 0.0, 999.0));
}

TEST(EmbreeScene, TiledGridIsWatertightAndEqualsOneTile) {
  TerrainParams p;
  p.crater_max_diameter_m = 60.0;
  const HeightField f = generate_lunar_terrain(p, {0.0, 120.0, 0.0, 90.0}, -1000.0);
  const EmbreeScene one(f);
  const EmbreeScene tiled(f, 7);  // 7-post tiles: many seams
  EXPECT_EQ(one.tiles(), 1);
  EXPECT_EQ(tiled.tiles(), ((f.cols - 2) / 6 + 1) * ((f.rows - 2) / 6 + 1));
  Rng rng(2);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 o(rng.uniform(5, 115), rng.uniform(5, 85), -900.0);
    const Vec3 d = Vec3(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), -1.0).normalized();
    const RayHit h1 = one.intersect(o, d, 0.0, 1e4), h2 = tiled.intersect(o, d, 0.0, 1e4);
    ASSERT_TRUE(h1.hit && h2.hit) << k;
    EXPECT_NEAR(h1.t_m, h2.t_m, 1e-3);
    // And both agree with the height field's own triangulation.
    const Vec3 q = o + h1.t_m * d;
    EXPECT_NEAR(q.z(), f.height_at(q.x(), q.y()), 2e-3);
  }
}

TEST(EmbreeScene, PacketAndSingleRaysAgree) {
  TerrainParams p;
  p.crater_max_diameter_m = 60.0;
  const HeightField f = generate_lunar_terrain(p, {0.0, 120.0, 0.0, 90.0}, -1000.0);
  const EmbreeScene scene(f);
  Rng rng(4);
  RTCRayHit16 packet;
  int valid[16];
  Vec3 o[16], d[16];
  for (int l = 0; l < 16; ++l) {
    o[l] = Vec3(rng.uniform(10, 110), rng.uniform(10, 80), -950.0);
    d[l] = Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), -1.0).normalized();
    const RTCRayHit one = make_rayhit(o[l], d[l], 0.0, 1e4);
    valid[l] = l == 5 ? 0 : -1;
    packet.ray.org_x[l] = one.ray.org_x, packet.ray.org_y[l] = one.ray.org_y, packet.ray.org_z[l] = one.ray.org_z;
    packet.ray.dir_x[l] = one.ray.dir_x, packet.ray.dir_y[l] = one.ray.dir_y, packet.ray.dir_z[l] = one.ray.dir_z;
    packet.ray.tnear[l] = one.ray.tnear, packet.ray.tfar[l] = one.ray.tfar, packet.ray.time[l] = 0.0f;
    packet.ray.mask[l] = one.ray.mask, packet.ray.id[l] = 0, packet.ray.flags[l] = 0;
    packet.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID, packet.hit.primID[l] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
  }
  scene.intersect16(valid, packet);
  for (int l = 0; l < 16; ++l) {
    if (!valid[l]) continue;
    const RayHit h = scene.intersect(o[l], d[l], 0.0, 1e4);
    ASSERT_TRUE(h.hit);
    EXPECT_NE(packet.hit.geomID[l], RTC_INVALID_GEOMETRY_ID);
    EXPECT_FLOAT_EQ(packet.ray.tfar[l], static_cast<float>(h.t_m)) << "lane " << l;
  }
}

TEST(EmbreeScene, ARidgeCastsAShadow) {
  HeightField f = plane(41, 41, 1.0, 0.0, 0.0, -1000.0);
  for (int i = 0; i < f.rows; ++i) f.z_m[f.index(i, 25)] = -990.0f;  // 10 m wall at x = 5
  const EmbreeScene scene(f);
  const Vec3 to_sun = Vec3(1.0, 0.0, 1.0).normalized();                       // 45 degrees from +x
  EXPECT_TRUE(scene.occluded(Vec3(0.0, 0.0, -999.99), to_sun, 0.0, 1e4));     // 5 m in front of the wall
  EXPECT_FALSE(scene.occluded(Vec3(-12.0, 0.0, -999.99), to_sun, 0.0, 1e4));  // 17 m: beyond the shadow
}

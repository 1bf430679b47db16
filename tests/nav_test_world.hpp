// Small worlds for the navigation tests: a procedural lunar terrain patch or a flat
// texture-less plane, its radiance map (default camera photometry) and reference map.
#pragma once
#include <memory>

#include "nav/reference_map.hpp"
#include "sim/camera/renderer.hpp"
#include "sim/terrain/procedural.hpp"

namespace nav_test {
using namespace pinpoint;

struct SmallWorld {
  std::shared_ptr<const Terrain> terrain;
  std::shared_ptr<const RadianceMap> radiance;
  std::shared_ptr<const nav::ReferenceMap> map;
  std::shared_ptr<const FastRenderer> renderer;
};

inline SmallWorld make_small_world(bool flat, double half_m = 1500.0, const CameraParams& cam = CameraParams{},
                                   int terrain_seed = 1) {
  HeightField f;
  if (flat) {
    f.cols = f.rows = static_cast<int>(2 * half_m / 2.0) + 1;
    f.post_m = 2.0;
    f.x0_m = f.y0_m = -half_m;
    f.z_m.assign(static_cast<size_t>(f.rows) * f.cols, -1000.0f);
  } else {
    TerrainParams tp;
    tp.crater_max_diameter_m = 300.0;
    tp.seed = terrain_seed;
    f = generate_lunar_terrain(tp, Extent{-half_m, half_m, -half_m, half_m}, -1000.0);
  }
  SmallWorld w;
  w.terrain = std::make_shared<const Terrain>(std::move(f));
  w.radiance = std::make_shared<const RadianceMap>(w.terrain, Photometry::from(cam), 0);
  w.map = std::make_shared<const nav::ReferenceMap>(w.radiance, 7);
  w.renderer = std::make_shared<const FastRenderer>(w.radiance);
  return w;
}
}  // namespace nav_test

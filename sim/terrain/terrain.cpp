#include "sim/terrain/terrain.hpp"

#include <chrono>
#include <cstdio>

#include "sim/terrain/dtm_import.hpp"
#include "sim/terrain/procedural.hpp"

namespace pinpoint {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Terrain::Terrain(HeightField field, int max_tile)
    : field_(std::move(field)), stats_(height_stats(field_)), scene_(field_, max_tile) {}

std::string Terrain::extent_text() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "x [%.1f, %.1f] m, y [%.1f, %.1f] m", field_.x0_m, field_.x_max_m(), field_.y0_m,
                field_.y_max_m());
  return buf;
}

double Terrain::ground_z_m(double x_m, double y_m) const {
  if (!field_.contains(x_m, y_m)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "ground below (%.1f, %.1f) m requested", x_m, y_m);
    throw OutOfTerrainError(std::string(buf) + " outside the terrain, " + extent_text());
  }
  const double top = stats_.max_m + 10.0;
  const RayHit h = scene_.intersect(Vec3(x_m, y_m, top), Vec3(0.0, 0.0, -1.0), 0.0, top - stats_.min_m + 20.0);
  if (!h.hit) return field_.height_at(x_m, y_m);  // only on an exact edge, where the grid ends
  return top - h.t_m;
}

std::shared_ptr<const Terrain> make_terrain(const Config& c, TerrainSetup* setup) {
  const auto t0 = std::chrono::steady_clock::now();
  const double base_z = -c.target.height_above_ground_m;
  HeightField f;
  char desc[512];
  if (c.terrain.source == "dtm") {
    DtmInfo info;
    f = load_dtm(c.terrain.dtm_path, &info);
    const HeightStats s = height_stats(f);
    for (float& z : f.z_m) z = static_cast<float>(z - s.mean_m + base_z);
    f.x0_m = -0.5 * (f.cols - 1) * f.post_m - c.terrain.dtm_offset_x_m;
    f.y0_m = -0.5 * (f.rows - 1) * f.post_m - c.terrain.dtm_offset_y_m;
    std::snprintf(desc, sizeof desc,
                  "DTM %s (%s, %dx%d posts of %.3f x %.3f m%s%s, %zu nodata filled) -> %dx%d posts at %.3f m",
                  info.path.c_str(), info.driver.c_str(), info.raster_cols, info.raster_rows, info.post_x_m,
                  info.post_y_m, info.geographic ? ", geographic" : "",
                  info.resampled ? ", resampled to square posts" : "", info.nodata_filled, f.cols, f.rows, f.post_m);
  } else {
    ProceduralStats ps;
    f = generate_lunar_terrain(c.terrain, required_extent(c), base_z, &ps);
    std::snprintf(desc, sizeof desc, "procedural seed %d: %dx%d posts at %.2f m, %d craters, %d boulders",
                  c.terrain.seed, f.cols, f.rows, f.post_m, ps.craters, ps.boulders);
  }
  const double load_s = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  auto terrain = std::make_shared<const Terrain>(std::move(f));
  if (setup) {
    setup->load_s = load_s;
    setup->bvh_s = seconds_since(t1);
    setup->description = desc;
  }
  return terrain;
}

}  // namespace pinpoint

// The terrain the simulator flies over: a HeightField plus its Embree scene, exposed to
// the sensors as a Surface. ground_z_m() casts a vertical ray with Embree (the radar
// altimeter's beam); outside the terrain it throws OutOfTerrainError instead of
// inventing a ground. Read-only after construction; shared by all worker threads.
#pragma once
#include <memory>
#include <string>

#include "sim/config.hpp"
#include "common/error.hpp"
#include "sim/surface.hpp"
#include "sim/terrain/embree_scene.hpp"
#include "sim/terrain/height_field.hpp"

namespace pinpoint {

// A sensor looked past the terrain's edge.
class Terrain final : public Surface {
 public:
  explicit Terrain(HeightField field, int max_tile = 32767);
  double ground_z_m(double x_m, double y_m) const override;
  const HeightField& field() const { return field_; }
  const EmbreeScene& scene() const { return scene_; }
  const HeightStats& stats() const { return stats_; }
  // "x [a, b] m, y [c, d] m" for error messages.
  std::string extent_text() const;

 private:
  HeightField field_;
  HeightStats stats_;
  EmbreeScene scene_;
};

struct TerrainSetup {
  double load_s = 0.0;  // generation or DTM import
  double bvh_s = 0.0;   // Embree scene build
  std::string description;
};

// The configured terrain (procedural over required_extent(), or the DTM placed with its
// centre + offset under the target and its mean height at -target.height_above_ground_m).
std::shared_ptr<const Terrain> make_terrain(const Config& config, TerrainSetup* setup = nullptr);

}  // namespace pinpoint

// The navigation camera's reference map: the terrain seen orthographically from nadir,
// with the camera's own photometry and sun, as a pyramid. Built once per world from the
// camera's radiance map (the same shading, shadows and albedo the frames are rendered
// with), so a frame and the map differ only by what the camera adds: perspective,
// parallax of the relief and the view-dependence of the photometric law.
//
// Level l has pixels of 2^l posts (level 0: one cell per pixel); pixel (row p, column q)
// covers x in [x0 + q res, x0 + (q + 1) res), y in [y0 + p res, y0 + (p + 1) res), so row
// 0 is the south edge (the height field's convention, not the camera's). A pixel is the
// exact box mean of the radiance map's nadir value L0 + (1 - kMuRef) Gz (four SAT
// look-ups per level-0 pixel, 2 x 2 means above), clamped to [0, 1] like a frame pixel.
#pragma once
#include <memory>
#include <vector>
#include <opencv2/core.hpp>

#include "sim/camera/radiance_map.hpp"
#include "sim/world.hpp"

namespace pinpoint::nav {

struct MapLevel {
  double res_m = 0.0;             // pixel size
  double x0_m = 0.0, y0_m = 0.0;  // south-west corner of pixel (0, 0)
  cv::Mat image;                  // CV_32F, rows = y
};

class ReferenceMap {
 public:
  ReferenceMap(std::shared_ptr<const RadianceMap> radiance, int levels);
  int levels() const { return static_cast<int>(levels_.size()); }
  const MapLevel& level(int l) const { return levels_[static_cast<size_t>(l)]; }
  const RadianceMap& radiance() const { return *radiance_; }
  // The map's terrain height (bilinear on the posts, or on the height pyramid's level l
  // for the mean over ~2^l posts), target frame z [m].
  double ground_z_m(double x_m, double y_m, int level = 0) const { return radiance_->height_at_level(level, x_m, y_m); }
  size_t bytes() const;

 private:
  std::shared_ptr<const RadianceMap> radiance_;
  std::vector<MapLevel> levels_;
};

// The world's map: from the fast renderer's radiance map when the world has one (no
// second shading pass), else from a radiance map built here with the camera's photometry.
std::shared_ptr<const ReferenceMap> reference_map_for(const World& world);

}  // namespace pinpoint::nav

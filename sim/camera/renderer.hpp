// One camera interface, two render paths. Both deliver the pixel value of spec §4's
// camera: the Lommel-Seeliger radiance (photometry.hpp) integrated over each pixel's
// footprint, exposed and clamped to [0, 1], row-major, row 0 = image top (+y).
//
//  - ReferenceRenderer: Embree ray casting, n x n stratified (jittered) samples per pixel
//    with a shadow ray per sample; the truth the fast path is checked against. Jitter
//    comes from a fixed per-pixel seed, so repeated renders give identical bits.
//  - FastRenderer: per sun direction, the RadianceMap (shaded + shadowed once); a frame
//    projects the (N+1)^2 pixel corners onto the terrain, takes for each pixel the box
//    through the mid-points of its footprint's edges and integrates it with four SAT
//    look-ups (four-corner difference). Parallax from relief is handled by projecting
//    each corner onto the terrain smoothed at the pixel's scale (two fixed-point
//    iterations on the height pyramid), so footprints tile the ground without gaps; the
//    residual (occlusion behind relief, within-pixel foreshortening) is bounded by the
//    fast-vs-reference tests. The SAT level is the coarsest whose blocks leave at least
//    min_cells_per_pixel (8) per pixel side, so large footprints read a small table that
//    stays in cache. Cost: O(N^2), independent of the altitude.
//
// Renderers are immutable and thread-safe; callers own the RenderScratch (no allocation
// per frame once it has grown to the frame size). A footprint that leaves the terrain
// raises OutOfTerrainError naming the camera position and the terrain extent.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "sim/camera/pinhole.hpp"
#include "sim/camera/radiance_map.hpp"
#include "sim/terrain/terrain.hpp"

namespace pinpoint {

struct RenderScratch {
  std::vector<double> buffer;
  std::vector<RadianceMap::SatView::Split> splits;
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // pixels: cam.size * cam.size floats.
  virtual void render(const Vec3& r_cam_m, const PinholeCamera& cam, RenderScratch& scratch, float* pixels) const = 0;
  virtual const char* name() const = 0;
  void render(const Vec3& r_cam_m, const PinholeCamera& cam, std::vector<float>& pixels) const;
};

class FastRenderer final : public Renderer {
 public:
  // min_cells_per_pixel: a frame reads the coarsest SAT level whose blocks still leave at
  // least this many per pixel side (the blocks cut by a box's edges are taken as
  // uniform); a huge value forces the exact level 0.
  static constexpr double kMinCellsPerPixel = 8.0;
  explicit FastRenderer(std::shared_ptr<const RadianceMap> map, double min_cells_per_pixel = kMinCellsPerPixel)
      : map_(std::move(map)), min_cells_per_pixel_(min_cells_per_pixel) {}
  using Renderer::render;
  void render(const Vec3& r_cam_m, const PinholeCamera& cam, RenderScratch& scratch, float* pixels) const override;
  const char* name() const override { return "fast"; }
  const RadianceMap& map() const { return *map_; }
  const std::shared_ptr<const RadianceMap>& shared_map() const { return map_; }

 private:
  std::shared_ptr<const RadianceMap> map_;
  double min_cells_per_pixel_;
};

class ReferenceRenderer final : public Renderer {
 public:
  ReferenceRenderer(std::shared_ptr<const Terrain> terrain, const Photometry& photometry, int samples_per_axis)
      : terrain_(std::move(terrain)), photometry_(photometry), samples_(samples_per_axis) {}
  using Renderer::render;
  void render(const Vec3& r_cam_m, const PinholeCamera& cam, RenderScratch& scratch, float* pixels) const override;
  const char* name() const override { return "reference"; }

 private:
  std::shared_ptr<const Terrain> terrain_;
  Photometry photometry_;
  int samples_;
};

struct RenderSetup {
  double radiance_map_s = 0.0;
};

// "fast" or "reference" (CameraParams::renderer); InputError for another name.
std::shared_ptr<const Renderer> make_renderer(const std::string& kind, std::shared_ptr<const Terrain> terrain,
                                              const CameraParams& params, RenderSetup* setup = nullptr,
                                              int threads = 0);

}  // namespace pinpoint

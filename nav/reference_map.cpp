#include "nav/reference_map.hpp"

#include <algorithm>

namespace pinpoint::nav {

ReferenceMap::ReferenceMap(std::shared_ptr<const RadianceMap> radiance, int levels) : radiance_(std::move(radiance)) {
  const HeightField& f = radiance_->terrain().field();
  const int rows = f.rows - 1, cols = f.cols - 1;  // cells
  // Level 0 from the SAT (unclamped, so that the coarser means are exact).
  cv::Mat raw(rows, cols, CV_32F);
  const double wz = 1.0 - kMuRef;
  for (int p = 0; p < rows; ++p) {
    double a[4], b[4], c[4], d[4];  // SAT at (q, p), (q + 1, p), (q, p + 1), (q + 1, p + 1)
    radiance_->sat_at(0, 0.0, static_cast<double>(p), a);
    radiance_->sat_at(0, 0.0, p + 1.0, c);
    float* out = raw.ptr<float>(p);
    for (int q = 0; q < cols; ++q) {
      radiance_->sat_at(0, q + 1.0, static_cast<double>(p), b);
      radiance_->sat_at(0, q + 1.0, p + 1.0, d);
      const double l0 = d[0] - b[0] - c[0] + a[0], gz = d[3] - b[3] - c[3] + a[3];
      out[q] = static_cast<float>(l0 + wz * gz);
      std::copy(b, b + 4, a);
      std::copy(d, d + 4, c);
    }
  }
  levels = std::max(1, levels);
  for (int l = 0; l < levels; ++l) {
    if (l > 0) {
      if (raw.rows < 4 || raw.cols < 4) break;
      cv::Mat half(raw.rows / 2, raw.cols / 2, CV_32F);
      for (int p = 0; p < half.rows; ++p) {
        const float* r0 = raw.ptr<float>(2 * p);
        const float* r1 = raw.ptr<float>(2 * p + 1);
        float* o = half.ptr<float>(p);
        for (int q = 0; q < half.cols; ++q) o[q] = 0.25f * (r0[2 * q] + r0[2 * q + 1] + r1[2 * q] + r1[2 * q + 1]);
      }
      raw = half;
    }
    MapLevel m;
    m.res_m = f.post_m * static_cast<double>(1 << l);
    m.x0_m = f.x0_m;
    m.y0_m = f.y0_m;
    m.image = cv::min(cv::max(raw, 0.0), 1.0);
    levels_.push_back(std::move(m));
  }
}

std::shared_ptr<const ReferenceMap> reference_map_for(const World& world) {
  std::shared_ptr<const RadianceMap> radiance;
  const NavParams& nav = world.config.nav;
  if (nav.map_sun_elevation_deg > 0.0) {
    // Shaded for the planned sun, not the flight's.
    CameraParams planned = world.config.camera;
    planned.sun_elevation_deg = nav.map_sun_elevation_deg;
    planned.sun_azimuth_deg = nav.map_sun_azimuth_deg;
    return std::make_shared<const ReferenceMap>(
        std::make_shared<const RadianceMap>(world.terrain, Photometry::from(planned)), nav.map_levels);
  }
  if (const auto* fast = dynamic_cast<const FastRenderer*>(world.renderer.get())) radiance = fast->shared_map();
  if (!radiance) radiance = std::make_shared<const RadianceMap>(world.terrain, Photometry::from(world.config.camera));
  return std::make_shared<const ReferenceMap>(std::move(radiance), world.config.nav.map_levels);
}

size_t ReferenceMap::bytes() const {
  size_t n = 0;
  for (const MapLevel& m : levels_) n += m.image.total() * m.image.elemSize();
  return n;
}

}  // namespace pinpoint::nav

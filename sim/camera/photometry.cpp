#include "sim/camera/photometry.hpp"

#include <cmath>

#include "sim/camera/pinhole.hpp"

namespace pinpoint {

double PinholeCamera::fov_rad() const { return 2.0 * std::atan(0.5 * k()); }

Vec3 sun_direction(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * M_PI / 180.0, a = azimuth_deg * M_PI / 180.0;
  return Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

Photometry Photometry::from(const CameraParams& p) {
  Photometry ph;
  ph.sun = sun_direction(p.sun_elevation_deg, p.sun_azimuth_deg);
  const double flat = lommel_seeliger(ph.sun.z(), 1.0);
  ph.scale = p.exposure / flat;  // gain * A with gain = exposure / (A * flat)
  return ph;
}

}  // namespace pinpoint

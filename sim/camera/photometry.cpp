#include "sim/camera/photometry.hpp"

#include <cmath>

#include "sim/camera/pinhole.hpp"

namespace pinpoint {

double PinholeCamera::fov_rad() const { return 2.0 * std::atan(0.5 * k()); }

Vec3 sun_direction(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * M_PI / 180.0, a = azimuth_deg * M_PI / 180.0;
  return Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

double mcewen_lunar_lambert_l(double a) { return 1.0 - 0.019 * a + 2.42e-4 * a * a - 1.46e-6 * a * a * a; }

Photometry Photometry::from(const CameraParams& p) {
  Photometry ph;
  ph.sun = sun_direction(p.sun_elevation_deg, p.sun_azimuth_deg);
  if (p.photometry == "lambert") {
    ph.w_ls = 0.0;
    ph.w_lambert = 1.0;
  } else if (p.photometry == "lunar-lambert") {
    const double l = mcewen_lunar_lambert_l(90.0 - p.sun_elevation_deg);
    ph.w_ls = 2.0 * l;
    ph.w_lambert = 1.0 - l;
  }
  const double flat = ph.law(ph.sun.z(), 1.0);
  ph.scale = p.exposure / flat;  // gain * A with gain = exposure / (A * flat)
  return ph;
}

}  // namespace pinpoint

// The down-looking pinhole camera of spec §4. Boresight along -z (nadir) at all times,
// placed at the lander position r_cam_m (target frame); image "up" is +y, image "right"
// is +x. Pixel (row i, column j) of an N x N image spans, in normalised sensor
// coordinates (sensor millimetres divided by the focal length),
//   tx in [(j / N - 1/2) k, ((j + 1) / N - 1/2) k],   ty in [(1/2 - (i + 1) / N) k, (1/2 - i / N) k],
// k = sensor_mm / focal_mm; the ray through (tx, ty) has direction (tx, ty, -1), so it
// meets the plane z = z_g at x = r.x + tx (r.z - z_g), y = r.y + ty (r.z - z_g).
// Row 0 is the image top (+y), column 0 the image left (-x); pixels are row-major.
#pragma once
#include "sim/config.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

struct PinholeCamera {
  int size = 16;
  double focal_mm = 50.0;
  double sensor_mm = 36.0;

  static PinholeCamera from(const CameraParams& p) { return {p.size, p.focal_mm, p.sensor_mm}; }
  double k() const { return sensor_mm / focal_mm; }  // full field width / distance
  // Normalised sensor x of column edge a (0..N) and y of row edge b (0..N).
  double tx_edge(double a) const { return (a / size - 0.5) * k(); }
  double ty_edge(double b) const { return (0.5 - b / size) * k(); }
  // Unit ray direction through the normalised sensor point (tx, ty).
  static Vec3 ray(double tx, double ty) { return Vec3(tx, ty, -1.0).normalized(); }
  // Full field of view [rad].
  double fov_rad() const;
};

}  // namespace pinpoint

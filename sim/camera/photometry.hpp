// Lunar photometry: the Lommel-Seeliger law, the classic model of the lunar regolith's
// single-scattering reflectance,
//   I / F = A a(p) mu0 / (mu0 + mu),   mu0 = cos(incidence) = n . s,  mu = cos(emission) = n . v,
// with s the unit vector to the sun, v the unit vector to the camera, A the normal albedo
// and a(p) the terrain's relative albedo; zero where mu0 <= 0 (self-shadow), mu <= 0
// (facet turned away) or the sun is blocked (cast shadow, a shadow ray towards s).
// No phase function: over a 40 degree field at fixed sun the phase angle spans at most
// 40 degrees, and a uniform phase factor is absorbed by the exposure.
// Exposure: pixel = clamp(gain * I/F, 0, 1) with gain chosen so that flat ground of
// relative albedo 1 seen at nadir gives CameraParams::exposure.
#pragma once
#include "sim/config.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

// Unit vector to the sun: azimuth from +x towards +y, elevation above the horizon.
Vec3 sun_direction(double elevation_deg, double azimuth_deg);

inline double lommel_seeliger(double mu0, double mu) { return (mu0 <= 0.0 || mu <= 0.0) ? 0.0 : mu0 / (mu0 + mu); }

struct Photometry {
  Vec3 sun = Vec3::UnitZ();
  double scale = 1.0;  // gain * A: pixel value per unit of a(p) * mu0 / (mu0 + mu)

  static Photometry from(const CameraParams& p);
  // Pixel value (before clamping) of a lit facet with normal n, seen along view v.
  double radiance(const Vec3& n, const Vec3& v_to_camera, double rel_albedo) const {
    return scale * rel_albedo * lommel_seeliger(n.dot(sun), n.dot(v_to_camera));
  }
};

}  // namespace pinpoint

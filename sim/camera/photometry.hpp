// Lunar photometry, I / F = A a(p) f(mu0, mu), mu0 = cos(incidence) = n . s,
// mu = cos(emission) = n . v, with s the unit vector to the sun, v the unit vector to the
// camera, A the normal albedo and a(p) the terrain's relative albedo; zero where mu0 <= 0
// (self-shadow), mu <= 0 (facet turned away) or the sun is blocked (cast shadow, a shadow
// ray towards s). Laws f (CameraParams::photometry):
//   "lommel-seeliger" (default): f = mu0 / (mu0 + mu), the regolith's single scattering;
//   "lambert": f = mu0 (no view dependence: what a Lambert material of a path tracer gives);
//   "lunar-lambert" (McEwen 1991): f = 2 L mu0 / (mu0 + mu) + (1 - L) mu0, L from McEwen's
//     fit L(a) = 1 - 0.019 a + 2.42e-4 a^2 - 1.46e-6 a^3 (a in degrees) at the nadir phase
//     angle a = 90 deg - sun elevation (0.415 at the default 30 deg sun).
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

// McEwen's limb-darkening weight of the lunar-Lambert law at phase angle `phase_deg`.
double mcewen_lunar_lambert_l(double phase_deg);

struct Photometry {
  Vec3 sun = Vec3::UnitZ();
  double scale = 1.0;  // gain * A: pixel value per unit of a(p) * f(mu0, mu)
  // f = w_ls mu0 / (mu0 + mu) + w_lam mu0: Lommel-Seeliger (1, 0), Lambert (0, 1),
  // lunar-Lambert (2 L, 1 - L). One form, so the renderers have one code path.
  double w_ls = 1.0;
  double w_lambert = 0.0;

  static Photometry from(const CameraParams& p);
  double law(double mu0, double mu) const {
    return (mu0 <= 0.0 || mu <= 0.0) ? 0.0 : w_ls * mu0 / (mu0 + mu) + w_lambert * mu0;
  }
  // d law / d mu (lit facets).
  double law_dmu(double mu0, double mu) const { return -w_ls * mu0 / ((mu0 + mu) * (mu0 + mu)); }
  // Pixel value (before clamping) of a lit facet with normal n, seen along view v.
  double radiance(const Vec3& n, const Vec3& v_to_camera, double rel_albedo) const {
    return scale * rel_albedo * law(n.dot(sun), n.dot(v_to_camera));
  }
};

}  // namespace pinpoint

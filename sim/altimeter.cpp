#include "sim/altimeter.hpp"

#include <cmath>

namespace pinpoint {

void RadarAltimeter::measure(const SensorContext& ctx, Rng& rng, Observation& obs) {
  const double true_alt = ctx.state.r_m.z() - ctx.surface.ground_z_m(ctx.state.r_m.x(), ctx.state.r_m.y());
  // Always draw both noise values, so the stream does not depend on the state.
  const double n_alt = rng.normal();
  const double n_vz = rng.normal();
  const double sigma_alt = std::hypot(p_.alt_sigma_m, p_.alt_sigma_frac * std::abs(true_alt));
  AltimeterSample& a = obs.altimeter;
  a.altitude_m = true_alt + sigma_alt * n_alt;
  a.vz_mps = ctx.state.v_mps.z() + p_.vz_sigma_mps * n_vz;
  a.valid = true_alt >= 0.0 && true_alt <= p_.max_range_m;
}

}  // namespace pinpoint

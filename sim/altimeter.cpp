#include "sim/altimeter.hpp"

#include <cmath>

namespace pinpoint {

void RadarAltimeter::reset(Rng& rng) {
  scale_ = 1.0 + p_.bias_frac;
  offset_m_ = 0.0;
  if (!env_.altimeter_varies()) return;
  const double n_scale = rng.normal(), n_offset = rng.normal();
  scale_ += env_.altimeter_bias_frac_sigma * n_scale;
  offset_m_ = env_.altimeter_bias_m_sigma * n_offset;
}

void RadarAltimeter::measure(const SensorContext& ctx, Rng& rng, Observation& obs) {
  const double true_alt = ctx.state.r_m.z() - ctx.surface.ground_z_m(ctx.state.r_m.x(), ctx.state.r_m.y());
  // Always draw both noise values, so the stream does not depend on the state.
  const double n_alt = rng.normal();
  const double n_vz = rng.normal();
  const double sigma_alt = std::hypot(p_.alt_sigma_m, p_.alt_sigma_frac * std::abs(true_alt));
  AltimeterSample& a = obs.altimeter;
  a.altitude_m = (scale_ == 1.0 && offset_m_ == 0.0 ? true_alt : true_alt * scale_ + offset_m_) + sigma_alt * n_alt;
  a.vz_mps = ctx.state.v_mps.z() + p_.vz_sigma_mps * n_vz;
  a.valid = true_alt >= 0.0 && true_alt <= p_.max_range_m;
}

}  // namespace pinpoint

#include "bridge/flight_config.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/format.hpp"

namespace pinpoint {

namespace {
// The navigator's terrain-relative navigation: the matcher's parameters from the camera
// and the [nav] table, the prior from the initial-condition box (its centre, uniform sigmas).
void set_navigation(const Config& world, flight::MonitorConfig& m) {
  m.trn.camera_k = static_cast<float>(world.camera.sensor_mm / world.camera.focal_mm);
  m.trn.search_sigmas = static_cast<float>(world.nav.search_sigmas);
  m.trn.min_peak = static_cast<float>(world.nav.min_peak);
  m.trn.min_contrast = static_cast<float>(world.nav.min_contrast);
  m.trn.fix_sigma_scale = static_cast<float>(world.nav.fix_sigma_scale);
  m.trn.fix_sigma_floor_px = static_cast<float>(world.nav.fix_sigma_floor_px);
  m.fix_gate_chi2 = static_cast<float>(world.nav.gate_chi2);
  for (int i = 0; i < 3; ++i) {
    const double wr = world.initial.r_max_m[i] - world.initial.r_min_m[i];
    const double wv = world.initial.v_max_mps[i] - world.initial.v_min_mps[i];
    m.prior_r_m[i] = static_cast<float>(0.5 * (world.initial.r_min_m[i] + world.initial.r_max_m[i]));
    m.prior_v_mps[i] = static_cast<float>(0.5 * (world.initial.v_min_mps[i] + world.initial.v_max_mps[i]));
    m.prior_r_sigma_m[i] = static_cast<float>(std::max(wr / std::sqrt(12.0), 1.0));
    m.prior_v_sigma_mps[i] = static_cast<float>(std::max(wv / std::sqrt(12.0), 0.1));
  }
}
}  // namespace

flight::FlightConfig flight_config(const Config& world, const std::string& source) {
  if (world.camera.size != flight::kImageSize) {
    throw InputError(source + ": camera.size = " + std::to_string(world.camera.size) +
                     ", but the flight module's network takes " + std::to_string(flight::kImageSize) + " x " +
                     std::to_string(flight::kImageSize) +
                     " frames (its compiled size): set camera.size = " + std::to_string(flight::kImageSize));
  }
  if (std::llround(world.episode.dt_s * 1e6) != flight::kGuidancePeriodUs) {
    const std::string built = format_double(static_cast<double>(flight::kGuidancePeriodUs) / 1e6);
    throw InputError(source + ": episode.dt_s = " + format_double(world.episode.dt_s) +
                     " s, but the flight module is built for a " + built +
                     " s guidance period (the network's time step): set episode.dt_s = " + built);
  }
  flight::FlightConfig c;
  c.tmax_n = static_cast<float>(world.vehicle.tmax_n);
  c.period_us = flight::kGuidancePeriodUs;
  const double hover_n = world.vehicle.wet_mass_kg * world.world.gravity_mps2;
  c.fallback_thrust_up_n = static_cast<float>(std::min(hover_n, world.vehicle.tmax_n));
  // The runtime monitor's model of the vehicle: nominal values (off unless enabled).
  const flight::AccelModel vehicle = accel_model(world);
  c.monitor.wet_mass_kg = vehicle.wet_mass_kg;
  c.monitor.exhaust_velocity_mps = vehicle.exhaust_velocity_mps;
  c.monitor.gravity_mps2 = vehicle.gravity_mps2;
  c.monitor.target_height_m = static_cast<float>(world.target.height_above_ground_m);
  c.monitor.target_vz_mps = static_cast<float>(world.target.v_mps.z());
  c.monitor.dry_mass_kg = static_cast<float>(world.vehicle.dry_mass_kg);
  // The world's glide slope; none (0 deg): the test never fails.
  const double glide_deg = world.episode.glide_slope_deg;
  c.monitor.glide_tan =
      glide_deg > 0.0 ? static_cast<float>(std::tan(glide_deg * 3.14159265358979323846 / 180.0)) : 1.0f;
  c.monitor.glide_min_z_m = glide_deg > 0.0 ? static_cast<float>(world.episode.glide_slope_min_z_m) : 1.0e30f;
  set_navigation(world, c.monitor);
  if (!flight::config_valid(c)) {
    throw InputError(source + ": vehicle.tmax_n = " + format_double(world.vehicle.tmax_n) +
                     " N gives a flight configuration the flight module refuses (" +
                     flight::to_string(flight::InitStatus::kConfig) + ")");
  }
  return c;
}

flight::AccelModel accel_model(const Config& world) {
  return flight::AccelModel{static_cast<float>(world.vehicle.wet_mass_kg),
                            static_cast<float>(world.vehicle.isp_s * world.vehicle.g0_mps2),
                            static_cast<float>(world.world.gravity_mps2), static_cast<float>(world.vehicle.tmax_n)};
}

std::vector<std::string> flight_computer_args(const flight::FlightConfig& c, int image_size) {
  const flight::MonitorConfig& m = c.monitor;
  return {"--tmax-n",
          format_double(c.tmax_n),
          "--fallback-n",
          format_double(c.fallback_thrust_up_n),
          "--period-us",
          std::to_string(c.period_us),
          "--image-size",
          std::to_string(image_size),
          "--assurance",
          m.enabled ? "1" : "0",
          "--monitor-mass-kg",
          format_double(m.wet_mass_kg),
          "--monitor-ve-mps",
          format_double(m.exhaust_velocity_mps),
          "--monitor-gravity",
          format_double(m.gravity_mps2),
          "--monitor-target-height-m",
          format_double(m.target_height_m),
          "--monitor-target-vz",
          format_double(m.target_vz_mps),
          "--monitor-dry-mass-kg",
          format_double(m.dry_mass_kg),
          "--monitor-glide-tan",
          format_double(m.glide_tan),
          "--monitor-glide-min-z-m",
          format_double(m.glide_min_z_m),
          "--monitor-prior-x-m",
          format_double(m.prior_r_m[0]),
          "--monitor-prior-y-m",
          format_double(m.prior_r_m[1]),
          "--monitor-prior-z-m",
          format_double(m.prior_r_m[2]),
          "--monitor-prior-x-sigma-m",
          format_double(m.prior_r_sigma_m[0]),
          "--monitor-prior-y-sigma-m",
          format_double(m.prior_r_sigma_m[1]),
          "--monitor-prior-z-sigma-m",
          format_double(m.prior_r_sigma_m[2]),
          "--monitor-prior-vx-mps",
          format_double(m.prior_v_mps[0]),
          "--monitor-prior-vy-mps",
          format_double(m.prior_v_mps[1]),
          "--monitor-prior-vz-mps",
          format_double(m.prior_v_mps[2]),
          "--monitor-prior-vx-sigma-mps",
          format_double(m.prior_v_sigma_mps[0]),
          "--monitor-prior-vy-sigma-mps",
          format_double(m.prior_v_sigma_mps[1]),
          "--monitor-prior-vz-sigma-mps",
          format_double(m.prior_v_sigma_mps[2]),
          "--monitor-fix-gate",
          format_double(m.fix_gate_chi2),
          "--monitor-camera-k",
          format_double(m.trn.camera_k),
          "--monitor-search-sigmas",
          format_double(m.trn.search_sigmas),
          "--monitor-min-peak",
          format_double(m.trn.min_peak),
          "--monitor-min-contrast",
          format_double(m.trn.min_contrast),
          "--monitor-fix-sigma-scale",
          format_double(m.trn.fix_sigma_scale),
          "--monitor-fix-sigma-floor-px",
          format_double(m.trn.fix_sigma_floor_px)};
}

}  // namespace pinpoint

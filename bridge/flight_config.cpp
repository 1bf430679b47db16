#include "bridge/flight_config.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/format.hpp"

namespace pinpoint {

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
          format_double(m.target_vz_mps)};
}

}  // namespace pinpoint

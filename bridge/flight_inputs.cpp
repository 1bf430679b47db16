#include "bridge/flight_inputs.hpp"

#include <cmath>
#include <cstring>

namespace pinpoint {

void flight_inputs(const Observation& obs, FlightInputs& out) {
  out.frame_present = obs.camera.size == flight::kImageSize &&
                      obs.camera.pixels.size() == static_cast<std::size_t>(flight::kImagePixels);
  out.altitude_m = static_cast<float>(obs.altimeter.altitude_m);
  out.vz_mps = static_cast<float>(obs.altimeter.vz_mps);
  out.altimeter_valid = obs.altimeter.valid;
  for (int i = 0; i < 3; ++i) out.sun_dir[i] = static_cast<float>(obs.camera.sun_dir[i]);
  if (out.frame_present) {
    std::memcpy(out.pixels, obs.camera.pixels.data(), sizeof out.pixels);
  } else {
    std::memset(out.pixels, 0, sizeof out.pixels);
  }
}

void observation_to_sensor(const Observation& obs, flight::link::SensorMsg& out, int64_t* t_us) {
  static_assert(sizeof out.pixels == sizeof FlightInputs::pixels, "one frame size");
  FlightInputs fi;
  flight_inputs(obs, fi);
  *t_us = std::llround(obs.t_s * 1e6);
  out.frame_present = fi.frame_present;
  out.frame_t_us = std::llround(obs.camera.t_s * 1e6);
  out.image_size = static_cast<uint16_t>(flight::kImageSize);
  out.altimeter_valid = obs.altimeter.valid;
  out.altitude_m = fi.altitude_m;
  out.vertical_velocity_mps = fi.vz_mps;
  std::memcpy(out.sun_dir, fi.sun_dir, sizeof out.sun_dir);
  std::memcpy(out.pixels, fi.pixels, sizeof out.pixels);
}

}  // namespace pinpoint

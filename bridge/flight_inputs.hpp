// bridge/flight_inputs.hpp - the one conversion between the world's observation and the
// flight module's inputs, and back from its thrust command to the world's. The trainer's
// rollouts, the in-process flight policy and the rig all convert through these, so the
// three see the same input bits.
#pragma once
#include <cstdint>

#include "pinpoint/flight/link.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "sim/observation.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

// What the flight network is given at one step, before its input normalisation:
// altitude and vertical velocity cast to float, the pixels as they are, the frame's sun
// direction. Without a frame of the flight module's size (no camera, another size) the
// pixels are zeros and frame_present is false; the executive flags such a step as a
// missing frame.
struct FlightInputs {
  float pixels[flight::kImagePixels];
  float sun_dir[3];
  float altitude_m;
  float vz_mps;
  bool altimeter_valid;  // the altimeter's own validity flag
  bool frame_present;
};
void flight_inputs(const Observation& obs, FlightInputs& out);

// The same as the flight module's sensor message (the rig's payload): time stamps in
// integer microseconds (rounded to nearest), the altimeter's validity flag.
void observation_to_sensor(const Observation& obs, flight::link::SensorMsg& out, int64_t* t_us);

// A flight thrust command [N, target frame] as the world's command.
inline Vec3 world_command(const float thrust_n[3]) { return Vec3(thrust_n[0], thrust_n[1], thrust_n[2]); }

}  // namespace pinpoint

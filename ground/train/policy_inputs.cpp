#include "ground/train/policy_inputs.hpp"

#include "pinpoint/flight/policy.hpp"
#include "pinpoint/flight/thrust.hpp"

namespace pinpoint::train {

void raw_policy_inputs(const Observation& obs, Mode mode, FlightInputs& fi, float st[kStateInputs]) {
  if (mode == Mode::kImage) {
    flight_inputs(obs, fi);
  } else {
    state_inputs(obs, st);
  }
}

void normalise_policy_inputs(Mode mode, const FrozenNormalisation& fz, const FlightInputs& fi,
                             const float st[kStateInputs], const pinpoint::flight::PolicyContext& ctx, float* in_u,
                             float* vec_u) {
  if (mode == Mode::kImage) {
    pinpoint::flight::normalise_inputs(fz.image, fi.pixels, fi.altitude_m, fi.vz_mps, ctx, in_u, vec_u);
  } else {
    for (int i = 0; i < kStateInputs; ++i) in_u[i] = (st[i] - fz.state_offset[i]) * fz.state_scale[i];
  }
}

Vec3 action_thrust_n(const float action[3], float tmax_n) {
  const pinpoint::flight::ThrustCommand tc = pinpoint::flight::action_to_thrust(action, tmax_n);
  return world_command(tc.thrust_n);
}

}  // namespace pinpoint::train

// ground/train/policy_inputs.hpp - the policy's side of one guidance step, shared by the
// rollout workers (collector.cpp) and AgentGuidance (agent_guidance.hpp), so that a policy
// flown behind the simulator's Guidance interface sees exactly the inputs it was trained
// on and its action reaches the engine the same way:
//   raw inputs      image mode: flight_inputs (pixels, altitude, vz as the flight module
//                   sees them); state mode: state_inputs (true r, v, m)
//   normalisation   u = (raw - offset) * scale with the agent's frozen statistics
//                   (image mode: flight::normalise_inputs, the flight module's own;
//                   state mode: per input; the vec rows are not touched)
//   thrust          the flight module's action_to_thrust (thrust.hpp)
#pragma once

#include "ground/train/agent.hpp"
#include "ground/train/obs_adapter.hpp"
#include "pinpoint/flight/context.hpp"
#include "sim/observation.hpp"
#include "sim/vec.hpp"

namespace pinpoint::train {

// Fills `fi` (image mode) or `st` (state mode) from the observation.
void raw_policy_inputs(const Observation& obs, Mode mode, FlightInputs& fi, float st[kStateInputs]);

// Normalised policy inputs: in_u gets kImagePixels (image) or kStateInputs (state) values,
// vec_u (image mode only) the flight::kVectorInputs values: the two normalised altimeter
// values, then the context `ctx` (ContextMemory::context).
void normalise_policy_inputs(Mode mode, const FrozenNormalisation& fz, const FlightInputs& fi,
                             const float st[kStateInputs], const pinpoint::flight::PolicyContext& ctx, float* in_u,
                             float* vec_u);

// What the flight executive remembers from step to step for the network's context
// (flight/context.hpp): the command it output last and the acceleration residual's
// memory. One per episode; context() once per step, before the network, remember() with
// the command that step flies.
struct ContextMemory {
  float n[3] = {0.0f, 0.0f, 0.0f};
  pinpoint::flight::AccelModel model;
  pinpoint::flight::AccelContext accel;
  explicit ContextMemory(const pinpoint::flight::AccelModel& m) : model(m) {
    pinpoint::flight::accel_context_reset(accel, m);
  }
  // The context of this step from its altimeter sample and the frame's sun direction.
  pinpoint::flight::PolicyContext context(const FlightInputs& fi) {
    const float r = pinpoint::flight::accel_context_step(accel, model, n, fi.altimeter_valid, fi.vz_mps);
    return pinpoint::flight::policy_context(n, model.tmax_n, fi.sun_dir, r);
  }
  void remember(const Vec3& thrust_n) {
    for (int i = 0; i < 3; ++i) n[i] = static_cast<float>(thrust_n[i]);
  }
};

// The thrust command [N, target frame] of an action (flight action_to_thrust).
Vec3 action_thrust_n(const float action[3], float tmax_n);

}  // namespace pinpoint::train

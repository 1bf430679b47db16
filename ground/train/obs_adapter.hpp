// ground/train/obs_adapter.hpp - from the simulator's Observation to the networks' raw
// inputs (before the running normalisation).
//
// Policy, image mode: exactly what the flight module sees, bridge/flight_inputs.hpp
// (FlightInputs, flight_inputs). The flight module then normalises them with
// flight::normalise_inputs (flight/policy.hpp), and so does the trainer.
//
// Policy, state mode (upper bound / debugging): the true state r (3, m), v (3, m/s) and
// the mass m (kg), as float, then r and v once more through symlog(x) = sign(x) ln(1 + |x|)
// (x in m and m/s). Why: the running normalisation divides r by its spread over whole
// descents (~1 km), so the metre that decides a landing would reach the network as 1e-3;
// the logarithmic copies keep metres and decimetres near the target distinguishable.
//
// Critic (spec section 5): v - v_targ (3, m/s), tgo (s), altitude z (m) from the truth,
// with v_targ, tgo of sim/reward.hpp velocity_target. tgo is capped at kTgoCapS (it is
// infinite when v_hat = 0). The asymmetric (privileged) critic sees, after those five,
// kPrivilegedInputs more: true r (3, m), v (3, m/s), m (kg), the episode's gravity and
// initial-mass scales, the failure axis one-hot (3; all zero without a failure), the
// failure factor (1 without) and the time since the start (s). Training only.
#pragma once

#include "bridge/flight_inputs.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "sim/config.hpp"
#include "sim/observation.hpp"
#include "sim/scenario.hpp"

namespace pinpoint::train {

inline constexpr int kImagePixels = pinpoint::flight::kImagePixels;
inline constexpr int kStateInputs = 13;
inline constexpr int kCriticInputs = 5;
inline constexpr int kPrivilegedInputs = 14;
inline constexpr int kCriticInputsMax = kCriticInputs + kPrivilegedInputs;
inline constexpr double kTgoCapS = 1000.0;

void state_inputs(const Observation& obs, float out[kStateInputs]);
void critic_inputs(const Observation& obs, const RewardParams& reward, float out[kCriticInputs]);
void privileged_inputs(const Observation& obs, const Scenario& scenario, float out[kPrivilegedInputs]);

}  // namespace pinpoint::train

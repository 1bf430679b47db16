// bridge/flight_fault.hpp - faults injected into the in-process flight module for the
// runtime-assurance campaigns (pinpoint eval --fault): what a flight computer meets in
// flight, made to happen at a chosen time of every episode. The flight module is not
// changed for them: the fault is done to its memory (the weight blob) or its inputs (the
// frame), as a single-event upset or a stuck camera would.
#pragma once

#include <cstdint>
#include <string>

#include "pinpoint/flight/weights.hpp"

namespace pinpoint {

enum class FlightFaultKind {
  kNone,
  kWeightFlip,   // one bit of the weight blob flipped, uniform over its bits (per episode)
  kStuckThrust,  // the network's z output bias driven to its ceiling: full thrust up
  kFrozenFrame,  // the camera repeats one frame (fresh time stamps) for duration_s
};

struct FlightFault {
  FlightFaultKind kind = FlightFaultKind::kNone;
  double t_s = 0.0;         // onset, seconds after the episode's start
  double duration_s = 5.0;  // frozen-frame: how long
  std::uint64_t seed = 1;   // weight-flip: the bit is drawn from (seed, scenario id)
};

// "none", "weight-flip@T", "stuck-thrust@T" or "frozen-frame@T+D" (seconds); InputError
// naming `option` and the value otherwise.
FlightFault parse_flight_fault(const std::string& spec, const std::string& option = "--fault");
// The spec back ("none", "frozen-frame@20+5").
std::string flight_fault_name(const FlightFault& f);

// The bit weight-flip flips in episode `scenario_id`: a bit index into the blob's bytes.
std::uint64_t fault_bit(const FlightFault& f, std::int64_t scenario_id, std::uint64_t blob_bytes);
// Flips bit `bit` of the `n` bytes at `bytes`.
void flip_bit(std::uint8_t* bytes, std::uint64_t n, std::uint64_t bit);
// Drives the z action's output bias to full thrust up (stuck-thrust), in either arithmetic.
void stick_thrust(flight::WeightBlobF32& w);
void stick_thrust(flight::WeightBlobQ15& w);

}  // namespace pinpoint

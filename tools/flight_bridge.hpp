// The bridge between the simulator's observation and the flight module's inputs, and the
// learned policy flown in-process behind the simulator's Guidance interface. The HIL
// harness (tools/hil/) converts through the very same function, so an in-process run and
// a rig run of the same scenarios see the same input bits.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/link.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

enum class FlightArith { kFloat, kFixed };
// "float" / "fixed"; InputError otherwise.
FlightArith parse_flight_arith(const std::string& name);

// Observation -> the flight module's sensor message (time stamps in integer us, pixels
// and altimeter values rounded to float32). No frame when the observation carries none
// of the flight module's size.
void observation_to_sensor(const Observation& obs, flight::link::SensorMsg& out, int64_t* t_us);

// Name of the shipped weight header (flight/generated/shipped_weights.hpp).
std::string shipped_policy_name();

// The shipped policy (flight/generated/shipped_weights.hpp) run through the flight
// executive in this process, one instance per thread.
class FlightPolicyGuidance final : public Guidance {
 public:
  explicit FlightPolicyGuidance(FlightArith arith);
  ~FlightPolicyGuidance() override;
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  uint32_t last_status() const { return last_status_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint32_t last_status_ = 0;
};

}  // namespace pinpoint

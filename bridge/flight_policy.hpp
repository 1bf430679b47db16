// bridge/flight_policy.hpp - the learned policy flown in-process through the flight
// executive behind the simulator's Guidance interface, and the weight sets it flies. Its
// inputs come from bridge/flight_inputs.hpp, as the rig's (bridge/hil/) do, so an
// in-process run and a rig run of the same scenarios see the same input bits.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "bridge/flight_fault.hpp"
#include "pinpoint/flight/executive.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

enum class FlightArith { kFloat, kFixed };
// "float" / "fixed"; InputError otherwise.
FlightArith parse_flight_arith(const std::string& name);

// Name of the shipped weight header (flight/generated/shipped_weights.hpp).
std::string shipped_policy_name();

// A weight set for the flight module other than the shipped header: a float blob and its
// quantised twin (the flight module's quantise_blob), shared read-only by every instance
// that flies it. `name` is what error messages call it (a file, a checkpoint).
struct FlightWeights {
  std::string name;
  std::unique_ptr<const flight::WeightBlobF32> f32;
  std::unique_ptr<const flight::WeightBlobQ15> q15;
};
// Checks the float blob with the flight module's init() (InputError naming `name` and the
// first failure) and makes its quantised twin.
std::shared_ptr<const FlightWeights> flight_weights(std::unique_ptr<flight::WeightBlobF32> f32,
                                                    const std::string& name);

// The raw weight-blob file of `pinpoint export --blob`: the bytes of one WeightBlobF32 as
// it lies in memory on the little-endian hosts and targets (sizeof(WeightBlobF32) bytes).
std::string weight_blob_bytes(const flight::WeightBlobF32& blob);
// Reads such a file: the size is checked, then flight_weights() validates it (version,
// arithmetic, shape, normalisation, exponents, finite values, content hash).
std::shared_ptr<const FlightWeights> read_weight_blob(const std::string& path);
// The same on the file's bytes, read already; `name` is the file in messages.
std::shared_ptr<const FlightWeights> parse_weight_blob(const std::string& bytes, const std::string& name);
// A policy run through the flight executive in this process, one instance per thread:
// the shipped header (flight/generated/shipped_weights.hpp), or `weights`, with the
// executive configured by `config`: always the one derivation from the world's
// (bridge/flight_config.hpp flight_config), so there is no default.
// It reports the network's state estimate (the read-out of format-5 blobs that have one):
// estimate_error() is its error at the last step the executive set kStatusEstimate.
// With config.monitor.enabled the executive's runtime assurance watches it, and
// assurance_switch() tells whether and when its fallback took over. `fault` is done to
// the instance's own copy of the weights or to its frames (bridge/flight_fault.hpp).
class FlightPolicyGuidance final : public Guidance,
                                   public EstimatingGuidance,
                                   public AssuredGuidance,
                                   public NavigatingGuidance {
 public:
  // map: the monitor's terrain-relative navigation map (flight/trn.hpp; nav/flight_map.hpp
  // builds it for a world), or nullptr: the navigator then fuses the network's read-out.
  FlightPolicyGuidance(FlightArith arith, std::shared_ptr<const FlightWeights> weights,
                       const flight::FlightConfig& config, const FlightFault& fault = {},
                       std::shared_ptr<const flight::TrnMapBlob> map = nullptr);
  ~FlightPolicyGuidance() override;
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  uint32_t last_status() const { return last_status_; }
  NavigationError estimate_error() const override { return estimate_error_; }
  AssuranceSwitch assurance_switch() const override;
  // The monitor's navigator against the truth at the last step (invalid without the monitor).
  NavigationError navigation_error() const override { return navigator_error_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint32_t last_status_ = 0;
  NavigationError estimate_error_;
  NavigationError navigator_error_;
};

// The monitor's reason bits (flight::MonitorReason) as names joined with '+'
// ("weights+consistency"), "" for none.
std::string monitor_reason_names(uint32_t bits);

}  // namespace pinpoint

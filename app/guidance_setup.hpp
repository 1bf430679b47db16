// app/guidance_setup.hpp - the guidance a run flies, by the name given on the command
// line: a policy of any origin behind sim/guidance.hpp (the ZEM/ZEV baseline, the shipped
// header, a training checkpoint, a weight blob), its flight executive configured from the
// world's configuration (bridge/flight_config.hpp).
#pragma once
#include <string>

#include "app/world_cache.hpp"
#include "bridge/flight_fault.hpp"
#include "sim/config.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

// "zemzev" (the baseline on the true state), "zemzev-informed" (told the failure: a
// privileged teacher), "adaptive" (failure-identifying fuel-optimal
// re-planning on the true state, sim/optimal/), "adaptive-informed" (the same told the
// failure by the scenario: the privileged teacher, not a flight law), "trn-zemzev" / "trn-adaptive"
// (ZEM/ZEV / the adaptive guidance on the terrain-relative navigation estimate, nav/) or "policy" (the shipped weights through the
// flight module, arithmetic "float" or "fixed"); InputError for an unknown name. The
// navigating guidance takes its terrain from `worlds` (the run's environments' world).
GuidanceFactory guidance_factory(const std::string& name, const Config& config, WorldCache& worlds,
                                 const std::string& arith = "float");

// The guidance a run flies, what its records call it, and whether it needs camera frames.
struct GuidanceSetup {
  GuidanceFactory make;
  std::string label;          // "zemzev", "policy random_seed1 float", "policy checkpoint:PATH (image, update 3) fixed"
  bool needs_camera = false;  // an image-mode policy: the flight network looks at the frames
};
// As guidance_factory, and for "policy" the weights of `weights` instead of the shipped
// header when it is not empty: a training checkpoint (OUT/checkpoint.bin of `pinpoint
// train`; image mode through the flight executive, float or its quantised twin; state
// mode in-process with the trainer's float forward pass, train::AgentGuidance) or a raw
// float weight blob (`pinpoint export --blob`). InputError naming the file for anything
// it cannot fly (missing, truncated, neither format, rejected by the flight module's
// init(), a state-mode policy in fixed point); `weights` with "zemzev" is an error.
// `flight` switches the flight executive's runtime monitor on and injects a fault
// (pinpoint eval --assurance, --fault); only a policy flown through the flight executive
// takes them (InputError otherwise).
// `option` is the command-line option that named the guidance, for the errors
// ("--shadow" for eval's second law).
// With the monitor, monitor_nav "trn" gives its navigator a terrain-relative navigation
// map built for the world flown (nav/flight_map.hpp: the check is independent of the
// network); "readout" none (the navigator fuses the network's own read-out).
struct FlightRunOptions {
  bool assurance = false;
  FlightFault fault;
  std::string monitor_nav = "trn";
};
GuidanceSetup guidance_setup(const std::string& name, const Config& config, const std::string& arith,
                             const std::string& weights, WorldCache& worlds, const FlightRunOptions& flight = {},
                             const std::string& option = "--guidance");
}  // namespace pinpoint

#include "app/guidance_setup.hpp"

#include <cstdio>
#include <filesystem>

#include "bridge/flight_config.hpp"
#include "bridge/flight_policy.hpp"
#include "ground/train/agent_guidance.hpp"
#include "ground/train/checkpoint.hpp"
#include "ground/train/export_policy.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "nav/flight_map.hpp"
#include "nav/trn_guidance.hpp"
#include "common/csv.hpp"
#include "sim/world.hpp"
#include "sim/optimal/adaptive_guidance.hpp"
#include "sim/zemzev.hpp"

namespace pinpoint {

GuidanceFactory guidance_factory(const std::string& name, const Config& config, WorldCache& worlds,
                                 const std::string& arith) {
  return guidance_setup(name, config, arith, "", worlds).make;
}

namespace {
std::string read_bytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a folder, not a weights file (a training run's checkpoint is FOLDER/checkpoint.bin)");
  }
  check_readable_file(path, "the weights file (--weights)");  // a FIFO or /dev/zero would never end
  return read_file(path, "the weights file (--weights)");
}

// The options as guidance_setup resolved them: the map built for the world.
struct ResolvedFlightOptions {
  FlightRunOptions o;
  std::shared_ptr<const flight::TrnMapBlob> map;
};

GuidanceFactory flight_policy(FlightArith a, std::shared_ptr<const FlightWeights> w, const Config& world,
                              const ResolvedFlightOptions& r) {
  flight::FlightConfig c = flight_config(world);
  c.monitor.enabled = r.o.assurance;
  const FlightFault f = r.o.fault;
  const std::shared_ptr<const flight::TrnMapBlob> map = r.map;
  // One instance now: weights the flight module rejects fail here, before any output.
  (void)FlightPolicyGuidance(a, w, c, f, map);
  return [a, w, c, f, map]() { return std::make_unique<FlightPolicyGuidance>(a, w, c, f, map); };
}

bool flight_options_set(const ResolvedFlightOptions& r) {
  return r.o.assurance || r.o.fault.kind != FlightFaultKind::kNone;
}
}  // namespace

namespace {
void refuse_weights(const std::string& name, const std::string& weights) {
  if (!weights.empty())
    throw InputError("--weights: only --guidance policy flies weights (got --guidance " + name + ")");
}

// The guidance laws on the true state: ZEM/ZEV and the adaptive guidance, blind to the
// failure or told it (a privileged teacher).
GuidanceSetup true_state_law(const std::string& name, const Config& config) {
  GuidanceSetup g;
  if (is_zemzev_law(name)) {
    const ZemZevParams p = zemzev_law_params(config, name);
    g.make = [p]() { return std::make_unique<ZemZevGuidance>(p); };
  } else {
    const AdaptiveParams p = adaptive_params(config, name == "adaptive-informed");
    g.make = [p]() { return std::make_unique<AdaptiveGuidance>(p); };
  }
  g.label = name;
  return g;
}

// ZEM/ZEV or the adaptive guidance on the terrain-relative navigation estimate; the map is
// built once per run, over the world the run's environments fly.
GuidanceSetup navigating_law(const std::string& name, const Config& config, WorldCache& worlds,
                             const std::string& option) {
  if (!config.camera.enabled)
    throw InputError(option + " " + name + ": needs camera frames, but camera.enabled = false");
  const auto map = nav::reference_map_for(*worlds.world(config));
  GuidanceSetup g;
  if (name == "trn-zemzev") {
    g.make = [map, config]() { return std::make_unique<nav::TrnZemZevGuidance>(map, config); };
  } else {
    g.make = [map, config]() { return std::make_unique<nav::TrnAdaptiveGuidance>(map, config); };
  }
  g.label = name;
  g.needs_camera = true;
  return g;
}

// A training checkpoint: the image GRU through the flight executive (its blob with the
// frozen input statistics); the state policy and the feed-forward ablation, which are not
// the flight network, in the trainer's float forward pass, in-process.
GuidanceSetup checkpoint_policy(const std::string& bytes, const std::string& weights, const Config& config,
                                FlightArith a, const std::string& arith, const ResolvedFlightOptions& o) {
  const train::Checkpoint ck = train::parse_checkpoint(bytes, weights);
  const train::Mode mode = train::parse_mode(ck.mode, weights + " (checkpoint mode)");
  std::shared_ptr<const train::Agent> agent = train::restore_agent(ck, weights);
  const bool state_mode = mode == train::Mode::kState;
  const bool in_process = state_mode || !agent->image_policy.recurrent;
  if (in_process && a == FlightArith::kFixed) {
    throw InputError(weights +
                     (state_mode ? ": a state-mode checkpoint with --arith fixed: state-mode policies run"
                                 : ": a feed-forward (recurrent = false) image checkpoint with --arith fixed: "
                                   "the ablation runs") +
                     " only in the trainer's float arithmetic");
  }
  if (ck.config_toml != to_toml(config)) {
    std::fprintf(stderr,
                 "%s: note: trained in another world configuration than the one it flies here (its training world is "
                 "in the checkpoint)\n",
                 weights.c_str());
  }
  GuidanceSetup g;
  g.label = "policy checkpoint:" + weights + " (" + ck.mode + ", update " + std::to_string(ck.updates) + ") " + arith;
  g.needs_camera = !state_mode;
  if (in_process && flight_options_set(o)) {
    throw InputError(weights +
                     ": --assurance and --fault need the flight executive, which flies only the recurrent "
                     "image network (this checkpoint runs in the trainer's forward pass)");
  }
  g.make = in_process ? train::agent_guidance_factory(agent, config)
                      : flight_policy(a, flight_weights(train::agent_blob(*agent), weights), config, o);
  return g;
}

// "policy": the shipped header, a checkpoint or a float weight blob.
GuidanceSetup policy(const Config& config, FlightArith a, const std::string& arith, const std::string& weights,
                     const ResolvedFlightOptions& o) {
  GuidanceSetup g;
  g.needs_camera = true;
  if (weights.empty()) {
    g.make = flight_policy(a, nullptr, config, o);
    g.label = "policy " + shipped_policy_name() + " " + arith;
    return g;
  }
  const std::string bytes = read_bytes(weights);
  if (train::looks_like_checkpoint(bytes)) return checkpoint_policy(bytes, weights, config, a, arith, o);
  if (bytes.size() != sizeof(flight::WeightBlobF32)) {
    throw InputError(
        weights + ": neither a training checkpoint (no PINPOINT-TRAIN-CHECKPOINT header) nor a float weight blob (" +
        std::to_string(bytes.size()) + " bytes, a blob has " + std::to_string(sizeof(flight::WeightBlobF32)) + ")");
  }
  g.make = flight_policy(a, parse_weight_blob(bytes, weights), config, o);
  g.label = "policy blob:" + weights + " " + arith;
  return g;
}
}  // namespace

GuidanceSetup guidance_setup(const std::string& name, const Config& config, const std::string& arith,
                             const std::string& weights, WorldCache& worlds, const FlightRunOptions& flight,
                             const std::string& option) {
  const FlightArith a = parse_flight_arith(arith);
  if (flight.monitor_nav != "trn" && flight.monitor_nav != "readout")
    throw InputError("--monitor-nav: '" + flight.monitor_nav + "' is neither trn nor readout");
  ResolvedFlightOptions r{flight, nullptr};
  if (name != "policy" && flight_options_set(r))
    throw InputError(
        "--assurance / --fault: only --guidance policy flies the flight executive's monitor (got --guidance " + name +
        ")");
  if (is_zemzev_law(name) || name == "adaptive" || name == "adaptive-informed") {
    refuse_weights(name, weights);
    return true_state_law(name, config);
  }
  if (name == "trn-zemzev" || name == "trn-adaptive") {
    refuse_weights(name, weights);
    return navigating_law(name, config, worlds, option);
  }
  if (name != "policy")
    throw InputError(option + ": unknown guidance '" + name +
                     "' (known: zemzev, zemzev-informed, zemzev-revealed, zemzev-probing, zemzev-lean, "
                     "zemzev-probing-lean (each also with the suffix -hold), adaptive, adaptive-informed, "
                     "trn-zemzev, trn-adaptive, policy)");
  if (flight.assurance && flight.monitor_nav == "trn") {
    if (!config.camera.enabled)
      throw InputError(
          "--assurance on with --monitor-nav trn: the navigator needs camera frames, but camera.enabled = false");
    r.map = nav::build_flight_map(*nav::reference_map_for(*worlds.world(config)), config);
  }
  return policy(config, a, arith, weights, r);
}

}  // namespace pinpoint

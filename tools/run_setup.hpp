// What every simulating subcommand shares: loading the configuration, making the
// environment and the guidance named on the command line, and recording the run's
// configuration and seed in its output folder.
#pragma once
#include <cstdint>
#include <string>

#include "sim/config.hpp"
#include "sim/guidance.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/world.hpp"

namespace pinpoint {

// Defaults when `path` is empty.
Config load_run_config(const std::string& path);
EnvironmentFactory environment_factory(const Config& config);
// The world of `config`, shared by everyone who asks while one holder keeps it alive.
std::shared_ptr<const World> shared_world(const Config& config);
// "zemzev" (the baseline on the true state), "trn-zemzev" (ZEM/ZEV on the terrain-relative
// navigation estimate, nav/) or "policy" (the shipped weights through the
// flight module, arithmetic "float" or "fixed"); InputError for an unknown name.
GuidanceFactory guidance_factory(const std::string& name, const Config& config, const std::string& arith = "float");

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
GuidanceSetup guidance_setup(const std::string& name, const Config& config, const std::string& arith,
                             const std::string& weights);
// The command line of this process, kept by main() for the run records.
void set_invocation(int argc, char** argv);
// Writes DIR/config.toml and DIR/run.json (command line, seed, guidance).
void record_run(const std::string& dir, const Config& config, uint64_t seed, const std::string& guidance);

}  // namespace pinpoint

// What every simulating subcommand shares: loading the configuration, making the
// environment and the guidance named on the command line, and recording the run's
// configuration and seed in its output folder.
#pragma once
#include <cstdint>
#include <string>

#include "sim/config.hpp"
#include "sim/guidance.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint {

// Defaults when `path` is empty.
Config load_run_config(const std::string& path);
EnvironmentFactory environment_factory(const Config& config);
// "zemzev" (the baseline on the true state) or "policy" (the shipped weights through the
// flight module, arithmetic "float" or "fixed"); InputError for an unknown name.
GuidanceFactory guidance_factory(const std::string& name, const Config& config, const std::string& arith = "float");
// The command line of this process, kept by main() for the run records.
void set_invocation(int argc, char** argv);
// Writes DIR/config.toml and DIR/run.json (command line, seed, guidance).
void record_run(const std::string& dir, const Config& config, uint64_t seed, const std::string& guidance);

}  // namespace pinpoint

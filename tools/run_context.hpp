// What every simulating subcommand shares: loading the configuration, making the
// environment, and recording the run's configuration and seed in its output folder. The
// guidance named on the command line is app/guidance_setup.hpp's.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/guidance_setup.hpp"
#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/scenario.hpp"

namespace pinpoint {

// Defaults when `path` is empty.
Config load_run_config(const std::string& path);
// The scenarios of a batch: the CSV `file` when given, else `episodes` (> 0, InputError
// naming --episodes otherwise) drawn under `seed`.
std::vector<Scenario> batch_scenarios(const Config& config, const std::string& file, int64_t episodes, uint64_t seed);
// The environments of `config`'s world, from the run's cache (its description printed once).
EnvironmentFactory environment_factory(const Config& config, WorldCache& worlds);
// The command line of this process, kept by main() for the run records.
void set_invocation(int argc, char** argv);
// Prints a world's one-line description on stderr as `command`'s (the line a training
// factory hands over: train::training_environment_factory).
std::function<void(const std::string&)> print_world(const std::string& command);
// Writes DIR/config.toml and DIR/run.json (command line, seed, guidance).
void record_run(const std::string& dir, const Config& config, uint64_t seed, const std::string& guidance);

}  // namespace pinpoint

// Registration of the `pinpoint` subcommands; each lives in its own cmd_*.cpp.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "sim/scenario.hpp"

namespace pinpoint {
// Checks an option's text before CLI11 converts it: seeds are unsigned and CLI11 would
// wrap "-1" to 2^64 - 1; thread counts would pass a negative number on.
inline CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
          return "must be an integer >= 0, got '" + s + "'";
        }
        // CLI11 saturates what does not fit: 2^64 would silently become 2^64 - 1.
        const std::string digits = s.substr(std::min(s.find_first_not_of('0'), s.size()));
        if (digits.size() > 20 || (digits.size() == 20 && digits > "18446744073709551615")) {
          return "must be at most 18446744073709551615 (64 bits), got '" + s + "'";
        }
        return std::string();
      },
      "INT>=0");
}

// The options of a batch of episodes, declared once for every command that flies one: the
// scenarios (a CSV file, or --episodes drawn from the configuration under --seed), the
// configuration, the output folder and the worker threads. Null fields are not declared.
struct BatchFlags {
  std::string* scenarios = nullptr;
  std::int64_t* episodes = nullptr;
  std::uint64_t* seed = nullptr;
  std::string* config = nullptr;
  std::string* out = nullptr;
  int* threads = nullptr;
  const char* episodes_help = "Number of episodes drawn from the configuration";
  const char* seed_help = "Master seed (scenario draws and sensor noise)";
  const char* threads_help = "Worker threads (0: all cores); results do not depend on it";
};
inline void add_batch_options(CLI::App& cmd, const BatchFlags& f) {
  CLI::Option* sc = nullptr;
  if (f.scenarios)
    sc = cmd.add_option("--scenarios", *f.scenarios, "Scenario CSV (" + std::string(kScenarioHeader) + ")");
  if (f.episodes) {
    CLI::Option* ep = cmd.add_option("--episodes", *f.episodes, f.episodes_help)->capture_default_str();
    if (sc) sc->excludes(ep);
  }
  if (f.seed) cmd.add_option("--seed", *f.seed, f.seed_help)->capture_default_str()->check(non_negative_integer());
  if (f.config) cmd.add_option("--config", *f.config, "Configuration TOML (defaults: the embedded spec values)");
  if (f.out) cmd.add_option("--out", *f.out, "Output folder")->required();
  if (f.threads) {
    cmd.add_option("--threads", *f.threads, f.threads_help)->capture_default_str()->check(non_negative_integer());
  }
}

void add_eval_command(CLI::App& app);
void add_sim_command(CLI::App& app);
void add_config_command(CLI::App& app);
void add_hil_command(CLI::App& app);
void add_weights_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_diagnose_command(CLI::App& app);
void add_readout_command(CLI::App& app);
void add_average_command(CLI::App& app);
void add_optimal_command(CLI::App& app);
void add_nav_profile_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_select_command(CLI::App& app);
void add_import_command(CLI::App& app);
}  // namespace pinpoint

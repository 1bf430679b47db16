// Registration of the `pinpoint` subcommands; each lives in its own cmd_*.cpp.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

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

void add_eval_command(CLI::App& app);
void add_sim_command(CLI::App& app);
void add_config_command(CLI::App& app);
void add_hil_command(CLI::App& app);
void add_weights_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_diagnose_command(CLI::App& app);
void add_optimal_command(CLI::App& app);
void add_nav_profile_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_select_command(CLI::App& app);
void add_import_command(CLI::App& app);
}  // namespace pinpoint

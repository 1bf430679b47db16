// pinpoint config: print the complete configuration (defaults, or a file over them).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "run_context.hpp"

namespace pinpoint {

void add_config_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("config", "Print the complete configuration: the embedded defaults, or FILE checked and applied over them");
  cmd->add_option("--config", *file, "Configuration TOML to check and show");
  cmd->callback([file]() { std::printf("%s", to_toml(load_run_config(*file)).c_str()); });
}

}  // namespace pinpoint

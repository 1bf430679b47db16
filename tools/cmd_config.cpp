// pinpoint config: print the complete configuration (defaults, or a file over them). A
// file's [train] table is checked as `pinpoint train` checks it, and printed after the
// world's tables when the file has one.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "common/file.hpp"
#include "ground/train/train_config.hpp"
#include "run_context.hpp"

namespace pinpoint {

void add_config_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "config", "Print the complete configuration: the embedded defaults, or FILE checked and applied over them");
  cmd->add_option("--config", *file, "Configuration TOML to check and show");
  cmd->callback([file]() {
    const Config config = load_run_config(*file);
    std::string text = to_toml(config);
    if (!file->empty()) {
      const std::string source = read_file(*file, "configuration file");
      if (source.find("[train]") != std::string::npos) {
        text += "\n" + train::train_config_toml(train::parse_train_config(source, *file));
      }
    }
    std::printf("%s", text.c_str());
  });
}

}  // namespace pinpoint

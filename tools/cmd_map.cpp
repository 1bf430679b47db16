// `pinpoint map`: the terrain-relative navigation map of the flight module's monitor
// (flight/trn.hpp) for a world: the reference map of nav/ (the world's terrain, the
// camera's photometry and the flight's sun) cut to the region the descents see and
// quantised (nav/flight_map.hpp), written as a generated header (OUT ends in .hpp) or as
// the raw blob the flight computer loads (--map FILE).
//   pinpoint map [--config C] --out flight/generated/trn_map_default.hpp | OUT.bin
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common/error.hpp"
#include "map_header.hpp"
#include "nav/flight_map.hpp"
#include "run_context.hpp"
#include "sim/world.hpp"

namespace pinpoint {

void add_map_command(CLI::App& app) {
  struct Options {
    std::string config, out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "map", "Write the flight monitor's terrain-relative navigation map for a world (a .hpp header or a raw blob)");
  cmd->add_option("--config", opt->config, "Configuration TOML (defaults: the embedded spec values)");
  cmd->add_option("--out", opt->out, "Output: a header (.hpp) for a flight image, else the raw blob (--map FILE)")
      ->required();
  cmd->callback([opt]() {
    const Config config = load_run_config(opt->config);
    if (!config.camera.enabled) throw InputError("map: camera.enabled = false: the map is for camera frames");
    const std::shared_ptr<const World> world = make_world(config);
    std::fprintf(stderr, "%s\n", world->describe().c_str());
    const auto blob = nav::build_flight_map(*nav::reference_map_for(*world), config);
    const std::string provenance =
        "pinpoint map" + (opt->config.empty() ? std::string() : " --config " + opt->config) + " --out " + opt->out;
    ground::map_export::write_trn_map(opt->out, *blob, provenance);
    std::printf("map: wrote %s (%u levels from %.0f m, crc %08x)\n", opt->out.c_str(), blob->levels,
                static_cast<double>(blob->level[0].res_m), blob->crc);
  });
}

}  // namespace pinpoint

#include "run_context.hpp"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/format.hpp"
#include "common/output_files.hpp"
#include "sim/world.hpp"

namespace pinpoint {

Config load_run_config(const std::string& path) { return path.empty() ? Config{} : load_config(path); }

std::vector<Scenario> batch_scenarios(const Config& config, const std::string& file, int64_t episodes, uint64_t seed) {
  if (!file.empty()) {
    std::vector<Scenario> scenarios = read_scenarios_csv(file);
    // The file's masses against this configuration's vehicle: no propellant is no descent.
    for (size_t i = 0; i < scenarios.size(); ++i) {
      const double wet = config.vehicle.wet_mass_kg * scenarios[i].m0_scale;
      if (!(wet > config.vehicle.dry_mass_kg)) {
        throw InputError(file + ": scenario id " + std::to_string(scenarios[i].id) + ": column 'm0_scale' value " +
                         format_double(scenarios[i].m0_scale) + " gives a wet mass of " + format_double(wet) +
                         " kg, not above vehicle.dry_mass_kg = " + format_double(config.vehicle.dry_mass_kg) + " kg");
      }
    }
    return scenarios;
  }
  if (episodes <= 0) throw InputError("--episodes: must be positive, got " + std::to_string(episodes));
  // A scenario is ~100 bytes and its record more: beyond this a batch is a mistake (and
  // CLI11 turns what does not fit into 64 bits into the largest value).
  constexpr int64_t kMaxEpisodes = 100000000;
  if (episodes > kMaxEpisodes) {
    throw InputError("--episodes: at most " + std::to_string(kMaxEpisodes) + " per run, got " +
                     std::to_string(episodes));
  }
  return sample_scenarios(config, seed, episodes);
}

EnvironmentFactory environment_factory(const Config& config, WorldCache& worlds) {
  // The terrain (and the camera's radiance map) is built once and shared by all threads.
  const std::shared_ptr<const World> world = worlds.world(config);
  std::fprintf(stderr, "%s\n", world->describe().c_str());
  return environment_factory(world);
}

namespace {
std::string& invocation() {
  static std::string s;
  return s;
}
}  // namespace

void set_invocation(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  invocation() = s;
}

void record_run(const std::string& dir, const Config& config, uint64_t seed, const std::string& guidance) {
  write_file_atomic((std::filesystem::path(dir) / "config.toml").string(), to_toml(config));
  nlohmann::json j{{"seed", seed},
                   {"guidance", guidance},
                   {"command", invocation()},
                   {"version", "0.1.0"},
                   {"instruction_set", PINPOINT_SIMD_NAME}};
  // A command line may hold bytes that are not UTF-8 (a file name): replaced by U+FFFD
  // in the record rather than refused.
  write_file_atomic((std::filesystem::path(dir) / "run.json").string(),
                    j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

std::function<void(const std::string&)> print_world(const std::string& command) {
  return [command](const std::string& d) { std::fprintf(stderr, "%s: %s\n", command.c_str(), d.c_str()); };
}

}  // namespace pinpoint

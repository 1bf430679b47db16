// pinpoint sim: one episode's full trajectory as CSV.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "run_context.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "sim/results_io.hpp"

namespace pinpoint {
namespace {

struct SimOptions {
  std::string guidance = "zemzev";
  std::string scenarios;
  int64_t id = 0;
  uint64_t seed = 1;
  std::string config;
  std::string out;
};

void run_sim(const SimOptions& o) {
  const Config config = load_run_config(o.config);
  Scenario scenario;
  if (o.scenarios.empty()) {
    if (o.id < 0) throw InputError("--id: must be >= 0, got " + std::to_string(o.id));
    scenario = sample_scenarios(config, o.seed, o.id + 1).back();
  } else {
    bool found = false;
    for (const Scenario& s : read_scenarios_csv(o.scenarios)) {
      if (s.id == o.id) {
        scenario = s;
        found = true;
      }
    }
    if (!found) throw InputError(o.scenarios + ": no scenario with id " + std::to_string(o.id));
  }
  const auto parent = std::filesystem::path(o.out).parent_path();
  if (!parent.empty()) prepare_output_dir(parent.string(), {std::filesystem::path(o.out).filename().string()});
  WorldCache worlds;
  auto guidance = guidance_factory(o.guidance, config, worlds)();
  auto env = environment_factory(config, worlds)();
  std::vector<TrajectoryRow> rows;
  const EpisodeRecord r = fly_episode(*env, *guidance, scenario, episode_noise_seed(o.seed, scenario.id), &rows);
  write_file_atomic(o.out, trajectory_csv(rows));
  std::printf(
      "episode %lld: pos_err %.3f m, vel_err %.3f m/s, fuel %.2f kg, tf %.2f s, success %d, violations %s -> %s\n",
      static_cast<long long>(scenario.id), r.pos_err_m, r.vel_err_mps, r.fuel_kg, r.tf_s, r.success ? 1 : 0,
      violation_names(r.violations).c_str(), o.out.c_str());
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd =
      app.add_subcommand("sim", "Fly one episode and write its trajectory (one row per guidance step) as CSV");
  cmd->add_option("--guidance", o->guidance, "Guidance law: zemzev")->capture_default_str();
  cmd->add_option("--scenarios", o->scenarios, "Scenario CSV to take the episode from (by --id)");
  cmd->add_option("--id", o->id, "Episode id: index of the seeded draw, or the id in --scenarios")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Master seed")->capture_default_str()->check(non_negative_integer());
  cmd->add_option("--config", o->config, "Configuration TOML");
  cmd->add_option("--out", o->out, "Trajectory CSV to write")->required();
  cmd->callback([o]() { run_sim(*o); });
}

}  // namespace pinpoint

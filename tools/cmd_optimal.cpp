// pinpoint optimal: the fuel-optimal descent of every scenario of a batch (the reference
// of every report's fuel column), written to OUT/optimal.csv for eval --optimal.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/error.hpp"
#include "sim/optimal/optimal_io.hpp"
#include "common/output_files.hpp"
#include "sim/scenario.hpp"

namespace pinpoint {
namespace {

struct OptimalCmdOptions {
  std::string scenarios;
  int64_t episodes = 100;
  uint64_t seed = 1;
  std::string config;
  std::string out;
  int threads = 0;
  int nodes = OptimalOptions{}.nodes;
};

void run_optimal(const OptimalCmdOptions& o) {
  const Config config = load_run_config(o.config);
  const std::vector<Scenario> scenarios = batch_scenarios(config, o.scenarios, o.episodes, o.seed);
  if (o.nodes < 4 || o.nodes > 1000) throw InputError("--nodes: must be in [4, 1000], got " + std::to_string(o.nodes));
  StagedOutputDir staged(o.out);
  record_run(staged.path(), config, o.seed, "optimal");
  OptimalOptions opt;
  opt.nodes = o.nodes;
  ProgressLine progress("optimal", "scenarios");
  const auto optima = solve_scenarios(config, scenarios, opt, o.threads,
                                      [&progress](size_t done, size_t total) { progress.update(done, total); });
  progress.finish();
  write_file_atomic((std::filesystem::path(staged.path()) / "optimal.csv").string(), optimal_csv(scenarios, optima));
  staged.commit();
  size_t ok = 0;
  double fuel = 0.0;
  for (size_t i = 0; i < optima.size(); ++i) {
    if (optima[i].ok()) {
      ++ok;
      fuel += optima[i].fuel_kg;
    } else {
      std::fprintf(stderr, "pinpoint: scenario %lld: %s\n", static_cast<long long>(scenarios[i].id),
                   optima[i].message.c_str());
    }
  }
  std::printf("fuel optimum: %zu/%zu scenarios feasible, mean %.2f kg over them; results in %s\n", ok, optima.size(),
              ok > 0 ? fuel / ok : std::nan(""), (std::filesystem::path(o.out) / "optimal.csv").string().c_str());
}

}  // namespace

void add_optimal_command(CLI::App& app) {
  auto o = std::make_shared<OptimalCmdOptions>();
  CLI::App* cmd = app.add_subcommand(
      "optimal", "Solve the fuel-optimal descent of every scenario (lossless convexification, GLPK): OUT/optimal.csv");
  BatchFlags batch{&o->scenarios, &o->episodes, &o->seed, &o->config, &o->out, &o->threads};
  batch.episodes_help = "Number of scenarios drawn from the configuration";
  batch.seed_help = "Master seed of the scenario draws (as pinpoint eval)";
  add_batch_options(*cmd, batch);
  cmd->add_option("--nodes", o->nodes, "Intervals of the discretisation")->capture_default_str();
  cmd->callback([o]() { run_optimal(*o); });
}

}  // namespace pinpoint

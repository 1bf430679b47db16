// pinpoint select --run DIR [--world run|defaults|FILE ...] [--episodes N] [--seed S]
// The final pick of a training run (app/checkpoint_selection.hpp): every candidate
// checkpoint of DIR flown through the flight module on N validation episodes of each
// world; DIR/selection.csv (one row per candidate and world, and its total) and
// DIR/selected.bin, a copy of the candidate with the lowest total score.
#include <cstdio>
#include <filesystem>

#include "app/checkpoint_selection.hpp"
#include "commands.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/output_files.hpp"

namespace pinpoint {
namespace {

struct SelectOptions {
  std::string run;
  std::vector<std::string> worlds{"run", "defaults"};
  std::int64_t episodes = 100;
  std::uint64_t seed = 2;
  int threads = 0;
  std::string arith = "float";
};

std::vector<SelectionWorld> load_worlds(const SelectOptions& o) {
  std::vector<SelectionWorld> out;
  for (const std::string& w : o.worlds) {
    const std::string path = w == "run" ? (std::filesystem::path(o.run) / "config.toml").string() : w;
    out.push_back({w, load_run_config(w == "defaults" ? std::string() : path)});
  }
  return out;
}

void print_selection(const Selection& s) {
  std::printf("%-48s %-10s %8s %9s %9s %9s %9s %10s\n", "candidate", "world", "landed", "pos mean", "pos max",
              "vel mean", "fuel", "score");
  for (const CandidateRow& r : s.rows) {
    std::printf("%-48s %-10s %7.1f%% %8.2fm %8.1fm %6.2fm/s %7.1fkg %10.2f\n",
                std::filesystem::path(r.file).filename().string().c_str(), r.world.c_str(),
                100.0 * r.summary.success_rate, r.summary.pos_err_m.mean, r.summary.pos_err_m.max,
                r.summary.vel_err_mps.mean, r.summary.fuel_kg.mean, r.score);
  }
}

void run_select(const SelectOptions& o) {
  if (o.episodes < 1) throw InputError("select: --episodes must be >= 1, not " + std::to_string(o.episodes));
  if (o.arith != "float" && o.arith != "fixed")
    throw InputError("select: --arith: unknown arithmetic '" + o.arith + "' (known: float, fixed)");
  const std::vector<std::string> files = run_candidates(o.run);
  prepare_output_dir(o.run, {"selection.csv", "selected.bin"});
  const std::vector<SelectionWorld> worlds = load_worlds(o);
  SelectionOptions so;
  so.episodes = o.episodes;
  so.seed = o.seed;
  so.threads = o.threads;
  so.arith = o.arith;
  ProgressLine progress("select", "episodes");
  so.progress = [&](const std::string& what, std::size_t done, std::size_t total) {
    progress.update(done, total, std::filesystem::path(what).filename().string());
  };
  WorldCache cache;
  const Selection s = select_checkpoint(files, worlds, so, cache);
  progress.finish();
  write_file_atomic((std::filesystem::path(o.run) / "selection.csv").string(), selection_csv(s));
  write_file_atomic((std::filesystem::path(o.run) / "selected.bin").string(), read_file(files[s.pick], "candidate"));
  print_selection(s);
  std::printf("picked %s -> %s\n", files[s.pick].c_str(),
              (std::filesystem::path(o.run) / "selected.bin").string().c_str());
}

}  // namespace

void add_select_command(CLI::App& app) {
  auto o = std::make_shared<SelectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "select", "Pick a training run's policy: fly its candidate checkpoints on validation episodes");
  cmd->add_option("--run", o->run, "Training run folder (candidate_<update>.bin, best.bin, checkpoint.bin)")
      ->required();
  cmd->add_option("--world", o->worlds,
                  "Validation worlds: run (the run's config.toml, with its operating envelope), defaults (the "
                  "embedded defaults) or a configuration TOML; repeat for several")
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Validation episodes per world")->capture_default_str();
  cmd->add_option("--seed", o->seed,
                  "Validation seed: keep it apart from the seed results are reported on (docs/results.md: 1)")
      ->capture_default_str()
      ->check(non_negative_integer());
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores); results do not depend on it")
      ->capture_default_str()
      ->check(non_negative_integer());
  cmd->add_option("--arith", o->arith, "Flight arithmetic the candidates fly in: float or fixed")
      ->capture_default_str();
  cmd->callback([o]() { run_select(*o); });
}

}  // namespace pinpoint

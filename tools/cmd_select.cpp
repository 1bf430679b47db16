// pinpoint select --run DIR [--world run|defaults|FILE ...] [--episodes N] [--seed S]
// The final pick of a training run (app/checkpoint_selection.hpp): every candidate
// checkpoint of DIR flown through the flight module on N validation episodes of each
// world; DIR/selection.csv (one row per candidate and world, and its total) and
// DIR/selected.bin, a copy of the candidate with the lowest total score.
// pinpoint select --checkpoint A --checkpoint B ... --world defaults|FILE ... --out DIR
// does the same for checkpoints of different runs (the finalists of several recipes on
// the same worlds, docs/results.md) and writes into DIR.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/checkpoint_selection.hpp"
#include "commands.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/output_files.hpp"

namespace pinpoint {
namespace {

struct SelectOptions {
  std::string run;
  std::vector<std::string> checkpoints;  // instead of --run: finalists of any runs
  std::string out;                       // with --checkpoint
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

// --checkpoint: the files as given, each once; no run folder, so no "run" world.
std::vector<std::string> finalist_files(const SelectOptions& o) {
  if (!o.run.empty()) throw InputError("select: give --run (a run's candidates) or --checkpoint (finalists), not both");
  if (o.out.empty())
    throw InputError("select: --checkpoint needs --out (the folder for selection.csv and selected.bin)");
  for (const std::string& w : o.worlds) {
    if (w == "run")
      throw InputError(
          "select: --world run needs --run; with --checkpoint name each world (defaults or a "
          "configuration TOML, e.g. a run's config.toml)");
  }
  std::vector<std::string> files;
  for (const std::string& f : o.checkpoints) {
    check_readable_file(f, "a checkpoint (--checkpoint)");
    if (std::find(files.begin(), files.end(), f) != files.end())
      throw InputError("select: --checkpoint " + f + " is given twice");
    files.push_back(f);
  }
  // The pick is copied to OUT/selected.bin: refuse a finalist there, or it would be overwritten.
  const std::filesystem::path target = std::filesystem::path(o.out) / "selected.bin";
  std::error_code ec;
  for (const std::string& f : files) {
    if (std::filesystem::equivalent(target, f, ec))
      throw InputError("select: --checkpoint " + f + " is " + target.string() +
                       ", which the pick would overwrite; give another --out");
  }
  return files;
}

void print_selection(const Selection& s, bool full_paths) {
  std::printf("%-48s %-10s %8s %9s %9s %9s %9s %10s\n", "candidate", "world", "landed", "pos mean", "pos max",
              "vel mean", "fuel", "score");
  for (const CandidateRow& r : s.rows) {
    std::printf("%-48s %-10s %7.1f%% %8.2fm %8.1fm %6.2fm/s %7.1fkg %10.2f\n",
                (full_paths ? r.file : std::filesystem::path(r.file).filename().string()).c_str(), r.world.c_str(),
                100.0 * r.summary.success_rate, r.summary.pos_err_m.mean, r.summary.pos_err_m.max,
                r.summary.vel_err_mps.mean, r.summary.fuel_kg.mean, r.score);
  }
}

void run_select(const SelectOptions& o) {
  if (o.episodes < 1) throw InputError("select: --episodes must be >= 1, not " + std::to_string(o.episodes));
  if (o.arith != "float" && o.arith != "fixed")
    throw InputError("select: --arith: unknown arithmetic '" + o.arith + "' (known: float, fixed)");
  const bool finalists = !o.checkpoints.empty();
  const std::vector<std::string> files = finalists ? finalist_files(o) : run_candidates(o.run);
  const std::string dir = finalists ? o.out : o.run;
  prepare_output_dir(dir, {"selection.csv", "selected.bin"});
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
  write_file_atomic((std::filesystem::path(dir) / "selection.csv").string(), selection_csv(s));
  write_file_atomic((std::filesystem::path(dir) / "selected.bin").string(), read_file(files[s.pick], "candidate"));
  print_selection(s, finalists);
  std::printf("picked %s -> %s\n", files[s.pick].c_str(),
              (std::filesystem::path(dir) / "selected.bin").string().c_str());
}

}  // namespace

void add_select_command(CLI::App& app) {
  auto o = std::make_shared<SelectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "select", "Pick a training run's policy: fly its candidate checkpoints on validation episodes");
  CLI::Option* run =
      cmd->add_option("--run", o->run, "Training run folder (candidate_<update>.bin, best.bin, checkpoint.bin)");
  CLI::Option* ck = cmd->add_option("--checkpoint", o->checkpoints,
                                    "Instead of --run: checkpoints of any runs to rank on the same worlds (the "
                                    "finalists of several recipes); repeat for each; needs --out and explicit "
                                    "--world values");
  cmd->add_option("--out", o->out, "With --checkpoint: the folder for selection.csv and selected.bin");
  run->excludes(ck);
  cmd->callback([o, run, ck]() {
    if (run->count() == 0 && ck->count() == 0) throw InputError("select: give --run DIR or --checkpoint FILE ...");
    run_select(*o);
  });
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
}

}  // namespace pinpoint

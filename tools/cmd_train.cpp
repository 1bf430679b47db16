// `pinpoint train`: recurrent PPO on the simulator (ground/train), a thin command.
//   pinpoint train --mode image|state [--config FILE] --out DIR [--resume] [--updates N]
//                  [--minutes M] [--episodes-per-update K] [--threads T] [--seed S]
// The [train] table of --config sets the hyper-parameters (ground/train/train_config.hpp);
// the command-line options override it. --resume continues DIR/checkpoint.bin with its
// own configuration and seed (only --updates, --minutes and --threads apply; a --mode,
// --config, --seed or --episodes-per-update that differs from the checkpoint's is
// refused). Without --resume, a folder that already holds a run is refused unless
// --overwrite is given (which removes that run's checkpoint, best.bin and logs first).
// Under `mpirun -np N` every rank trains (the Trainer splits the work, trainer.hpp) and
// rank 0 alone checks and replaces OUT, writes and prints.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/trainer.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "run_processes.hpp"
#include "common/error.hpp"

namespace pinpoint {
namespace {

namespace fs = std::filesystem;

// The files of a training run; any of them in OUT means OUT holds a run.
const char* const kRunFiles[] = {"checkpoint.bin", "best.bin", "train.csv", "eval.csv", "train.toml"};

void refuse_existing_run(const std::string& out, bool overwrite) {
  std::string found;
  for (const char* f : kRunFiles) {
    std::error_code ec;
    if (fs::exists(fs::path(out) / f, ec)) found += (found.empty() ? "" : ", ") + std::string(f);
  }
  const std::size_t candidates = train::candidate_updates(out).size();
  if (candidates > 0) found += (found.empty() ? "" : ", ") + std::to_string(candidates) + " candidate_<update>.bin";
  if (found.empty()) return;
  if (!overwrite) {
    throw InputError(out + ": holds a training run (" + found +
                     "); continue it with --resume, train into a new folder, or replace it with --overwrite");
  }
  for (const char* f : kRunFiles) {
    std::error_code ec;
    fs::remove(fs::path(out) / f, ec);
    if (ec) throw InputError((fs::path(out) / f).string() + ": --overwrite cannot remove it: " + ec.message());
  }
  train::prune_candidates(out, {});
  std::fprintf(stderr, "train: --overwrite: removed the earlier run's %s in %s\n", found.c_str(), out.c_str());
}

// --resume continues the checkpoint's own run: an explicit option that says otherwise is
// a mistake (it would be silently ignored), one that agrees is accepted.
void refuse_resume_conflicts(const std::string& mode, const std::string& config, bool seed_given, std::uint64_t seed,
                             int episodes, const train::Checkpoint& ck, const std::string& ck_path) {
  const std::string keep =
      "; --resume continues with the checkpoint's own (drop the option, or train into a new folder)";
  if (!mode.empty() && train::mode_name(train::parse_mode(mode, "--mode")) != ck.mode) {
    throw InputError("--mode " + mode + " conflicts with " + ck_path + " (mode " + ck.mode + ")" + keep);
  }
  if (seed_given && seed != ck.seed) {
    throw InputError("--seed " + std::to_string(seed) + " conflicts with " + ck_path + " (seed " +
                     std::to_string(ck.seed) + ")" + keep);
  }
  const train::TrainConfig ck_tc = train::parse_train_config(ck.train_toml, ck_path + " (train)");
  if (episodes > 0 && episodes != ck_tc.episodes_per_update) {
    throw InputError("--episodes-per-update " + std::to_string(episodes) + " conflicts with " + ck_path + " (" +
                     std::to_string(ck_tc.episodes_per_update) + ")" + keep);
  }
  if (config.empty()) return;
  if (to_toml(load_run_config(config)) != ck.config_toml) {
    throw InputError("--config " + config + ": its world configuration differs from that of " + ck_path + keep);
  }
  train::TrainConfig tc = train::load_train_config(config);
  if (!mode.empty()) tc.mode = train::parse_mode(mode, "--mode");
  if (episodes > 0) tc.episodes_per_update = episodes;
  tc.threads = ck_tc.threads;  // --threads may change on resume
  if (train::train_config_toml(tc) != train::train_config_toml(ck_tc)) {
    throw InputError("--config " + config + ": its [train] table differs from that of " + ck_path + keep);
  }
}

struct TrainOptions {
  std::string mode;
  std::string config;
  std::string out;
  bool resume = false;
  bool overwrite = false;
  std::int64_t updates = -1;
  double minutes = -1.0;
  int episodes = 0;
  int threads = 0;
  std::uint64_t seed = 1;
  // Which options were given on the command line (CLI11's counts).
  bool seed_given = false, updates_given = false, minutes_given = false, episodes_given = false;
  std::string minutes_text;
};

void check_train_options(const TrainOptions& o) {
  if (o.updates < 0 && o.minutes < 0 && !o.updates_given && !o.minutes_given) {
    throw InputError("train: give --updates N and/or --minutes M");
  }
  if (o.updates_given && o.updates < 1) {
    throw InputError("--updates: must be >= 1 (the total number of updates to reach), got " +
                     std::to_string(o.updates));
  }
  if (o.minutes_given && !(o.minutes > 0.0 && o.minutes < 1e7)) {
    throw InputError("--minutes: must be a positive number of minutes, got " + o.minutes_text);
  }
  if (o.threads < 0 || o.episodes < 0 || (o.episodes_given && o.episodes < 1)) {
    throw InputError("train: --threads and --episodes-per-update must be >= 1");
  }
  if (o.threads > 256) throw InputError("train: --threads: at most 256, got " + std::to_string(o.threads));
  if (o.resume && o.overwrite)
    throw InputError("train: --resume continues the run in OUT, --overwrite replaces it: give one");
}

// The trainer of a new run, or of the run in OUT continued from its checkpoint.
std::unique_ptr<train::Trainer> make_trainer(const TrainOptions& o, Processes& procs) {
  if (o.resume) {
    const std::string ck_path = (std::filesystem::path(o.out) / "checkpoint.bin").string();
    const train::Checkpoint ck = train::read_checkpoint(ck_path);
    refuse_resume_conflicts(o.mode, o.config, o.seed_given, o.seed, o.episodes, ck, ck_path);
    // The factory needs the checkpoint's mode (state mode does not render).
    const train::Mode mode = train::parse_mode(ck.mode, "checkpoint mode");
    return train::Trainer::resume(
        o.out, [mode](const Config& c) { return train::training_environment_factory(c, mode, print_world("train")); },
        o.threads, &procs);
  }
  if (procs.writer()) refuse_existing_run(o.out, o.overwrite);
  const Config config = load_run_config(o.config);
  train::TrainConfig tc = o.config.empty() ? train::TrainConfig{} : train::load_train_config(o.config);
  if (!o.mode.empty()) tc.mode = train::parse_mode(o.mode, "--mode");
  if (o.episodes > 0) tc.episodes_per_update = o.episodes;
  if (o.threads > 0) tc.threads = o.threads;
  // The state policy never looks at the camera: the factory does not render for it.
  return std::make_unique<train::Trainer>(
      config, tc, o.seed, o.out, train::training_environment_factory(config, tc.mode, print_world("train")), &procs);
}

// Runs the trainer within the budget, a live line per update and a note per evaluation.
void run_training(train::Trainer& trainer, const TrainOptions& o, Processes& procs) {
  const train::TrainConfig& tc = trainer.train_config();
  if (procs.writer()) {
    std::fprintf(
        stderr,
        "train: mode %s, %d episodes/update, %d process(es) x %d thread(s), seed %llu, from update %lld -> %s\n",
        train::mode_name(tc.mode), tc.episodes_per_update, procs.size(), tc.threads,
        static_cast<unsigned long long>(trainer.seed()), static_cast<long long>(trainer.updates()), o.out.c_str());
  }
  const std::int64_t start = trainer.updates();
  const bool by_updates = o.updates >= 0 && (o.minutes < 0);
  ProgressLine progress("train", by_updates ? "upd" : "s", by_updates);
  const auto t0 = std::chrono::steady_clock::now();
  trainer.run(
      train::Budget{o.updates, o.minutes},
      [&](const train::UpdateRow& r) {
        char extra[256];
        std::snprintf(extra, sizeof extra,
                      "upd %lld  ep %lld  %.0f steps/s  pos %.1f m  vel %.2f m/s  ret %.2f  kl %.4f",
                      static_cast<long long>(r.update), static_cast<long long>(r.episodes), r.steps_per_s, r.pos_mean,
                      r.vel_mean, r.mean_return, r.diag.kl);
        if (by_updates) {
          progress.update(static_cast<size_t>(r.update - start), static_cast<size_t>(o.updates - start), extra);
        } else {
          const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double total = 60.0 * o.minutes;
          progress.update(static_cast<size_t>(std::min(el, total)), static_cast<size_t>(total), extra);
        }
      },
      [&](const train::EvalRow& e) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "eval @ upd %lld: pos %.2f m (max %.2f)  vel %.2f m/s (max %.2f)  fuel %.1f kg  success %.0f%%%s",
                      static_cast<long long>(e.update), e.pos_mean, e.pos_max, e.vel_mean, e.vel_max, e.fuel_mean,
                      100.0 * e.success, e.best ? "  best -> best.bin" : "");
        progress.note(line);
      });
  if (!procs.writer()) return;
  progress.finish();
  std::printf("train: %lld updates done; %s, %s\n", static_cast<long long>(trainer.updates()),
              trainer.csv_path().c_str(), trainer.checkpoint_path().c_str());
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto opt = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train the guidance policy with recurrent PPO");
  cmd->add_option("--mode", opt->mode, "image (the paper's) or state (the true state: upper bound)");
  cmd->add_option("--config", opt->config, "TOML configuration (world tables and [train])");
  cmd->add_option("--out", opt->out, "Output folder: train.csv, checkpoint.bin, config.toml, train.toml")->required();
  cmd->add_flag("--resume", opt->resume, "Continue from OUT/checkpoint.bin");
  cmd->add_flag("--overwrite", opt->overwrite,
                "Replace the run in OUT (its checkpoint, best.bin and logs are removed)");
  CLI::Option* updates_opt =
      cmd->add_option("--updates", opt->updates, "Stop when this many updates are done in total");
  CLI::Option* minutes_opt = cmd->add_option("--minutes", opt->minutes, "Wall-time budget of this session");
  CLI::Option* episodes_opt =
      cmd->add_option("--episodes-per-update", opt->episodes, "Episodes per PPO update (overrides [train])");
  cmd->add_option("--threads", opt->threads, "Rollout worker threads (results do not depend on it)")
      ->check(non_negative_integer());
  CLI::Option* seed_opt =
      cmd->add_option("--seed", opt->seed, "Master seed")->capture_default_str()->check(non_negative_integer());
  cmd->callback([opt, seed_opt, updates_opt, minutes_opt, episodes_opt]() {
    opt->seed_given = seed_opt->count() > 0;
    opt->updates_given = updates_opt->count() > 0;
    opt->minutes_given = minutes_opt->count() > 0;
    opt->episodes_given = episodes_opt->count() > 0;
    if (opt->minutes_given) opt->minutes_text = minutes_opt->as<std::string>();
    check_train_options(*opt);
    Processes& procs = processes();
    const std::unique_ptr<train::Trainer> trainer = make_trainer(*opt, procs);
    run_training(*trainer, *opt, procs);
  });
}

}  // namespace pinpoint

// `pinpoint train`: recurrent PPO on the simulator (ground/train), a thin command.
//   pinpoint train --mode image|state [--config FILE] --out DIR [--resume] [--updates N]
//                  [--minutes M] [--episodes-per-update K] [--threads T] [--seed S]
// The [train] table of --config sets the hyper-parameters (ground/train/train_config.hpp);
// the command-line options override it. --resume continues DIR/checkpoint.bin with its
// own configuration and seed (only --updates, --minutes and --threads apply).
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
#include "run_setup.hpp"
#include "sim/error.hpp"

namespace pinpoint {

void add_train_command(CLI::App& app) {
  struct Options {
    std::string mode;
    std::string config;
    std::string out;
    bool resume = false;
    std::int64_t updates = -1;
    double minutes = -1.0;
    int episodes = 0;
    int threads = 0;
    std::uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train", "Train the guidance policy with recurrent PPO");
  cmd->add_option("--mode", opt->mode, "image (the paper's) or state (the true state: upper bound)");
  cmd->add_option("--config", opt->config, "TOML configuration (world tables and [train])");
  cmd->add_option("--out", opt->out, "Output folder: train.csv, checkpoint.bin, config.toml, train.toml")->required();
  cmd->add_flag("--resume", opt->resume, "Continue from OUT/checkpoint.bin");
  cmd->add_option("--updates", opt->updates, "Stop when this many updates are done in total");
  cmd->add_option("--minutes", opt->minutes, "Wall-time budget of this session");
  cmd->add_option("--episodes-per-update", opt->episodes, "Episodes per PPO update (overrides [train])");
  cmd->add_option("--threads", opt->threads, "Rollout worker threads (results do not depend on it)");
  cmd->add_option("--seed", opt->seed, "Master seed")->capture_default_str();
  cmd->callback([opt]() {
    const Options& o = *opt;
    if (o.updates < 0 && o.minutes < 0) throw InputError("train: give --updates N and/or --minutes M");
    if (o.threads < 0 || o.episodes < 0) throw InputError("train: --threads and --episodes-per-update must be >= 1");
    std::unique_ptr<train::Trainer> trainer;
    if (o.resume) {
      if (!o.mode.empty() || !o.config.empty() || o.episodes > 0) {
        std::fprintf(stderr, "train: --resume uses the checkpoint's mode, configuration and seed\n");
      }
      // The factory needs the checkpoint's mode (state mode does not render).
      const train::Mode mode = train::parse_mode(
          train::read_checkpoint((std::filesystem::path(o.out) / "checkpoint.bin").string()).mode, "checkpoint mode");
      trainer = train::Trainer::resume(
          o.out, [mode](const Config& c) { return train::training_environment_factory(c, mode); }, o.threads);
    } else {
      const Config config = load_run_config(o.config);
      train::TrainConfig tc = o.config.empty() ? train::TrainConfig{} : train::load_train_config(o.config);
      if (!o.mode.empty()) tc.mode = train::parse_mode(o.mode, "--mode");
      if (o.episodes > 0) tc.episodes_per_update = o.episodes;
      if (o.threads > 0) tc.threads = o.threads;
      // The state policy never looks at the camera: the factory does not render for it.
      trainer = std::make_unique<train::Trainer>(config, tc, o.seed, o.out,
                                                 train::training_environment_factory(config, tc.mode));
    }
    const train::TrainConfig& tc = trainer->train_config();
    std::fprintf(stderr, "train: mode %s, %d episodes/update, %d thread(s), seed %llu, from update %lld -> %s\n",
                 train::mode_name(tc.mode), tc.episodes_per_update, tc.threads,
                 static_cast<unsigned long long>(trainer->seed()), static_cast<long long>(trainer->updates()),
                 o.out.c_str());
    const std::int64_t start = trainer->updates();
    const bool by_updates = o.updates >= 0 && (o.minutes < 0);
    ProgressLine progress("train", by_updates ? "upd" : "s", by_updates);
    const auto t0 = std::chrono::steady_clock::now();
    trainer->run(train::Budget{o.updates, o.minutes}, [&](const train::UpdateRow& r) {
      char extra[256];
      std::snprintf(extra, sizeof extra, "upd %lld  ep %lld  %.0f steps/s  pos %.1f m  vel %.2f m/s  ret %.2f  kl %.4f",
                    static_cast<long long>(r.update), static_cast<long long>(r.episodes), r.steps_per_s, r.pos_mean,
                    r.vel_mean, r.mean_return, r.diag.kl);
      if (by_updates) {
        progress.update(static_cast<size_t>(r.update - start), static_cast<size_t>(o.updates - start), extra);
      } else {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double total = 60.0 * o.minutes;
        progress.update(static_cast<size_t>(std::min(el, total)), static_cast<size_t>(total), extra);
      }
    }, [&](const train::EvalRow& e) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "eval @ upd %lld: pos %.2f m (max %.2f)  vel %.2f m/s (max %.2f)  fuel %.1f kg  success %.0f%%%s",
                    static_cast<long long>(e.update), e.pos_mean, e.pos_max, e.vel_mean, e.vel_max, e.fuel_mean,
                    100.0 * e.success, e.best ? "  best -> best.bin" : "");
      progress.note(line);
    });
    progress.finish();
    std::printf("train: %lld updates done; %s, %s\n", static_cast<long long>(trainer->updates()),
                trainer->csv_path().c_str(), trainer->checkpoint_path().c_str());
  });
}

}  // namespace pinpoint

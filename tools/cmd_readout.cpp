// pinpoint readout --checkpoint FILE --out DIR [--episodes N] [--validation M] [--epochs E]
//                  [--threads T]
// Fits the state read-out of an image-mode checkpoint (ground/train/readout.hpp): the
// policy, frozen, flies N deterministic episodes of its training world; a small MLP is
// fitted from its GRU states to the true position and velocity and scored on M of the
// run's validation episodes. DIR/readout.bin is the checkpoint with the read-out (export
// puts it into the flight blob as the network's state estimate), DIR/readout_profile.csv
// the read-out's and the training head's errors per 100 m of height.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/readout.hpp"

namespace pinpoint {

namespace {

void print_readout_bands(const train::ReadoutResult& r) {
  for (int b = 0; b < train::kAuxBands; ++b) {
    const int hi = b + 1 < train::kAuxBands ? static_cast<int>(train::kAuxBandFirstBin[b + 1] * train::kAuxBinM) : -1;
    std::printf("readout: z in [%g, %s) m: position RMSE %.2f m (training head %.2f), velocity %.3f m/s (%.3f)\n",
                train::kAuxBandFirstBin[b] * train::kAuxBinM, hi < 0 ? "inf" : std::to_string(hi).c_str(),
                r.readout.pos_rmse(b), r.aux.pos_rmse(b), r.readout.vel_rmse(b), r.aux.vel_rmse(b));
  }
}

}  // namespace

void add_readout_command(CLI::App& app) {
  struct Options {
    std::string checkpoint, out;
    int episodes = 400, validation = 100, threads = 1;
    train::ReadoutFitConfig fit;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("readout", "Fit the policy's state read-out (telemetry for the monitor)");
  cmd->add_option("--checkpoint", opt->checkpoint, "Image-mode training checkpoint")->required();
  cmd->add_option("--episodes", opt->episodes, "Deterministic flights to fit on")->capture_default_str();
  cmd->add_option("--validation", opt->validation, "Validation episodes to score on")->capture_default_str();
  cmd->add_option("--epochs", opt->fit.epochs, "Passes over the samples")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Worker threads (results do not depend on it)")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder (readout.bin, readout_profile.csv)")->required();
  cmd->callback([opt]() {
    const Options& o = *opt;
    for (const auto& [name, v] : {std::pair{"--episodes", o.episodes}, std::pair{"--validation", o.validation},
                                  std::pair{"--epochs", o.fit.epochs}, std::pair{"--threads", o.threads}}) {
      if (v < 1) throw InputError(std::string("readout: ") + name + " must be >= 1, not " + std::to_string(v));
    }
    const train::Checkpoint ck = train::read_checkpoint(o.checkpoint);
    std::error_code ec;
    if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec)) {
      throw InputError(o.out + ": --out must be a folder, and a file is in the way");
    }
    ensure_writable_dir(o.out);
    std::printf("readout: flying %d + %d deterministic episodes of %s (fit + validation), then fitting\n", o.episodes,
                o.validation, o.checkpoint.c_str());
    std::fflush(stdout);
    std::optional<ProgressLine> progress;  // from the fit's first epoch: the flights before it are not epochs
    const train::ReadoutResult r = train::fit_checkpoint_readout(
        ck, o.checkpoint,
        [](const Config& c) {
          return train::training_environment_factory(c, train::Mode::kImage, print_world("readout"));
        },
        o.episodes, o.validation, o.threads, o.fit,
        [&](int epoch, double loss) {
          if (!progress) progress.emplace("readout fit", "epoch");
          progress->update(static_cast<size_t>(epoch), static_cast<size_t>(o.fit.epochs),
                           "loss " + std::to_string(loss));
        });
    if (progress) progress->finish();
    const std::filesystem::path dir(o.out);
    train::write_checkpoint((dir / "readout.bin").string(), r.checkpoint);
    write_file_atomic((dir / "readout_profile.csv").string(), train::readout_profile_csv(r));
    std::printf("readout: fitted on %ld steps, scored on %ld steps of %d validation episodes\n", r.train_steps,
                r.validation_steps, r.validation_episodes);
    print_readout_bands(r);
    std::printf("readout: wrote %s and %s\n", (dir / "readout.bin").c_str(), (dir / "readout_profile.csv").c_str());
  });
}

}  // namespace pinpoint

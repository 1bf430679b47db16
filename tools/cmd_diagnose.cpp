// pinpoint diagnose --checkpoint FILE [--episodes N] [--threads T] --out DIR
// The auxiliary state head of an image- or state-mode checkpoint flown over N
// deterministic evaluation episodes of its run (ground/train/diagnose.hpp): DIR/aux_profile.csv
// with the head's position and velocity RMS error per 100 m of height above the target,
// and for a head that regresses the failure DIR/failure_id.csv: its identification
// against the time since the start.
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "run_context.hpp"
#include "ground/train/diagnose.hpp"
#include "ground/train/env_factory.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"

namespace pinpoint {

void add_diagnose_command(CLI::App& app) {
  struct Options {
    std::string checkpoint, out;
    int episodes = 100;
    int threads = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("diagnose", "Auxiliary state head: position/velocity error against altitude");
  cmd->add_option("--checkpoint", opt->checkpoint, "Training checkpoint (checkpoint.bin or best.bin)")->required();
  cmd->add_option("--episodes", opt->episodes, "Deterministic evaluation episodes of the run")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Worker threads (results do not depend on it)")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder (aux_profile.csv, failure_id.csv)")->required();
  cmd->callback([opt]() {
    const Options& o = *opt;
    if (o.episodes < 1) throw InputError("diagnose: --episodes must be >= 1, not " + std::to_string(o.episodes));
    if (o.threads < 1) throw InputError("diagnose: --threads must be >= 1, not " + std::to_string(o.threads));
    const train::Checkpoint ck = train::read_checkpoint(o.checkpoint);
    const train::Mode mode = train::parse_mode(ck.mode, o.checkpoint);
    const train::AuxProfile p = train::aux_profile(
        ck, o.checkpoint,
        [mode](const Config& c) { return train::training_environment_factory(c, mode, print_world("diagnose")); },
        o.episodes, o.threads);
    std::error_code ec;
    if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec)) {
      throw InputError(o.out + ": --out must be a folder, and a file is in the way");
    }
    ensure_writable_dir(o.out);
    const std::string path = (std::filesystem::path(o.out) / "aux_profile.csv").string();
    write_file_atomic(path, train::aux_profile_csv(p));
    std::printf("diagnose: %d episodes, terminal errors %.2f m, %.2f m/s\n", p.episodes, p.pos_mean_m, p.vel_mean_mps);
    for (int b = 0; b < train::kAuxBands; ++b) {
      std::printf("diagnose: z in [%g, %s) m: aux position RMSE %.2f m, velocity RMSE %.3f m/s\n",
                  train::kAuxBandFirstBin[b] * train::kAuxBinM,
                  b + 1 < train::kAuxBands
                      ? std::to_string(static_cast<int>(train::kAuxBandFirstBin[b + 1] * train::kAuxBinM)).c_str()
                      : "inf",
                  p.aux.pos_rmse(b), p.aux.vel_rmse(b));
    }
    std::printf("diagnose: wrote %s\n", path.c_str());
    if (p.failure_head) {
      const std::string fpath = (std::filesystem::path(o.out) / "failure_id.csv").string();
      write_file_atomic(fpath, train::failure_id_csv(p));
      const train::FailureId& f = p.aux.failure;
      for (int k = 0; k < train::kFailureIdBins; ++k) {
        if (f.n[k] <= 0) continue;
        std::printf("diagnose: t in [%g, %s) s: failure axis right %.1f %% of steps, factor error %.3f (mean)\n",
                    train::kFailureIdStartS[k],
                    k + 1 < train::kFailureIdBins
                        ? std::to_string(static_cast<int>(train::kFailureIdStartS[k + 1])).c_str()
                        : "inf",
                    100.0 * f.axis_right[k] / f.n[k], f.factor_abs_err[k] / f.n[k]);
      }
      std::printf("diagnose: wrote %s\n", fpath.c_str());
    }
  });
}

}  // namespace pinpoint

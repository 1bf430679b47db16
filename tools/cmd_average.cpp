// pinpoint average --checkpoint A --checkpoint B ... --out FILE [--overwrite]
// Writes the weight average of one run's checkpoints (ground/train/weight_average.hpp):
// a checkpoint that eval, sweep, readout and export take like any other.
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "ground/train/weight_average.hpp"

namespace pinpoint {

void add_average_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> checkpoints;
    std::string out;
    bool overwrite = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("average", "Average the weights of one run's checkpoints (a candidate for eval and export)");
  cmd->add_option("--checkpoint", opt->checkpoints, "A checkpoint of the run; repeat (at least two)")->required();
  cmd->add_option("--out", opt->out, "The averaged checkpoint (a file)")->required();
  cmd->add_flag("--overwrite", opt->overwrite, "Replace FILE if it exists");
  cmd->callback([opt]() {
    const Options& o = *opt;
    if (o.checkpoints.size() < 2) {
      throw InputError("average: give at least two --checkpoint files, got " + std::to_string(o.checkpoints.size()));
    }
    std::error_code ec;
    for (const std::string& c : o.checkpoints) {
      if (std::filesystem::equivalent(c, o.out, ec)) {
        throw InputError(o.out + ": --out is one of the checkpoints averaged; write the average elsewhere");
      }
    }
    if (std::filesystem::exists(o.out, ec) && !o.overwrite) {
      throw InputError(o.out + ": exists; give --overwrite to replace it");
    }
    // Its folder is made if missing, like the output folders of the other commands.
    const std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
    if (!parent.empty()) ensure_writable_dir(parent.string());
    std::vector<train::Checkpoint> cks;
    for (const std::string& c : o.checkpoints) cks.push_back(train::read_checkpoint(c));
    const train::WeightAverage avg = train::average_checkpoints(cks, o.checkpoints);
    train::write_checkpoint(o.out, avg.checkpoint);
    std::printf("average: %zu checkpoints (updates", cks.size());
    for (const train::Checkpoint& c : cks) std::printf(" %lld", static_cast<long long>(c.updates));
    std::printf("), input normalisations within %.3f %% of the latest's -> %s\n", 100.0 * avg.normalisation_shift,
                o.out.c_str());
  });
}

}  // namespace pinpoint

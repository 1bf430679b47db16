// `pinpoint import`: an ONNX graph of the flight network (ours from `pinpoint export
// --onnx`, or the same CNN-GRU exported by PyTorch under the names of docs/python.md) ->
// a training checkpoint that `pinpoint export` turns into a flight header and `pinpoint
// eval --guidance policy --weights` flies (ground/onnx/onnx_checkpoint.hpp).
//   pinpoint import --onnx FILE --out CHECKPOINT [--frame-norm none|standardise] [--config WORLD.toml] [--overwrite]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "ground/onnx/onnx_checkpoint.hpp"
#include "ground/train/checkpoint.hpp"
#include "common/csv.hpp"

namespace pinpoint {

void add_import_command(CLI::App& app) {
  struct Options {
    std::string onnx, out, frame_norm, config;
    bool overwrite = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("import", "Read an ONNX graph of the flight network into a training checkpoint");
  cmd->add_option("--onnx", opt->onnx, "ONNX graph of one step (pinpoint export --onnx, or PyTorch's; docs/python.md)")
      ->required();
  cmd->add_option("--out", opt->out, "Checkpoint to write (for pinpoint export and pinpoint eval --weights)")
      ->required();
  cmd->add_option("--frame-norm", opt->frame_norm,
                  "none or standardise: the frame normalisation the graph's frame input has had (required when the "
                  "graph's metadata does not say)");
  cmd->add_option("--config", opt->config,
                  "World configuration (TOML) the checkpoint records (default: the graph's, "
                  "else the embedded defaults)");
  cmd->add_flag("--overwrite", opt->overwrite, "Replace an existing --out file");
  cmd->callback([opt]() {
    const Options& o = *opt;
    if (!o.overwrite && std::filesystem::exists(o.out)) {
      throw InputError("import: " + o.out + " exists; --overwrite replaces it");
    }
    check_readable_file(o.onnx, "an ONNX model");
    onnx::ImportOptions io;
    if (!o.frame_norm.empty()) io.frame_norm = o.frame_norm;
    if (!o.config.empty()) io.config_path = o.config;
    const train::Checkpoint ck = onnx::checkpoint_from_onnx(read_file(o.onnx, "ONNX model"), o.onnx, io);
    train::write_checkpoint(o.out, ck);
    std::printf("import: wrote %s (image-mode checkpoint, %zu parameters, seed %llu, %lld updates) from %s\n",
                o.out.c_str(), ck.params.size(), static_cast<unsigned long long>(ck.seed),
                static_cast<long long>(ck.updates), o.onnx.c_str());
  });
}

}  // namespace pinpoint

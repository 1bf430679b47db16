// `pinpoint export`: a training checkpoint (image mode) -> the flight module's generated
// weight header (float blob + its quantised twin), with provenance and the measured
// action errors (ground/train/export_policy.hpp).
//   pinpoint export --checkpoint FILE [--out HEADER] [--blob FILE] [--onnx FILE] [--arith float|fixed] [--episodes N]
// The header always carries both arithmetics; --arith names the one the export is
// checked for before writing: float requires the flight float path to reproduce the
// trainer's deterministic actions within 1e-5, fixed requires the float->fixed error
// within --fixed-tolerance (default 0.05). Both errors go into the provenance.
// --blob also (or instead of --out) writes the float WeightBlobF32 as raw bytes, the file
// `pinpoint eval --guidance policy --weights FILE` flies (bridge/flight_policy.hpp).
// --onnx also writes the flight network as an ONNX graph of one step (ground/onnx/,
// docs/python.md), which `pinpoint import --onnx` reads back into a checkpoint.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "run_context.hpp"
#include "bridge/flight_policy.hpp"
#include "ground/onnx/onnx_checkpoint.hpp"
#include "ground/onnx/policy_graph.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/export_policy.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "weights_header.hpp"

namespace pinpoint {

namespace {

struct ExportOptions {
  std::string checkpoint;
  std::string out;
  std::string blob;
  std::string onnx;
  std::string arith = "float";
  int episodes = 5;
  double fixed_tolerance = 0.05;
};

// The files asked for, each written atomically, once the checks have passed.
void write_exports(const ExportOptions& o, const train::Checkpoint& ck, const train::ExportResult& r) {
  if (!o.blob.empty()) {
    write_file_atomic(o.blob, weight_blob_bytes(*r.f32));
    std::printf("export: wrote %s (float weight blob, %zu bytes, hash %016llx)\n", o.blob.c_str(), sizeof *r.f32,
                static_cast<unsigned long long>(r.f32->content_hash));
  }
  if (!o.onnx.empty()) {
    const std::string graph = onnx::checkpoint_onnx(ck, o.checkpoint);
    write_file_atomic(o.onnx, graph);
    std::printf("export: wrote %s (ONNX graph of one step, opset %lld, %zu bytes)\n", o.onnx.c_str(),
                static_cast<long long>(onnx::kOpset), graph.size());
  }
  if (o.out.empty()) return;
  try {
    ground::weights_export::write_weights_header(o.out, *r.f32, r.provenance);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::printf("export: wrote %s (namespace pinpoint::flight::generated::%s)\n", o.out.c_str(),
              ground::weights_export::header_name_for(o.out).c_str());
}

void run_export(const ExportOptions& o) {
  const FlightArith arith = parse_flight_arith(o.arith);
  if (o.episodes < 1) throw InputError("export: --episodes must be >= 1");
  if (o.out.empty() && o.blob.empty() && o.onnx.empty()) {
    throw InputError("export: give --out HEADER, --blob FILE and/or --onnx FILE");
  }
  const train::Checkpoint ck = train::read_checkpoint(o.checkpoint);
  const std::string command = "pinpoint export --checkpoint " + o.checkpoint +
                              (o.out.empty() ? "" : " --out " + o.out) + (o.blob.empty() ? "" : " --blob " + o.blob) +
                              (o.onnx.empty() ? "" : " --onnx " + o.onnx) + " --arith " + o.arith;
  const train::ExportResult r = train::export_checkpoint(
      ck, o.checkpoint,
      [](const Config& c) {
        return train::training_environment_factory(c, train::Mode::kImage, print_world("export"));
      },
      o.episodes, command);
  std::printf("export: %ld recorded steps; max action error float %.3g, float->fixed %.3g\n", r.float_errors.steps,
              r.float_errors.max_error, r.fixed_errors.max_error);
  if (arith == FlightArith::kFloat && !(r.float_errors.max_error <= 1e-5)) {
    throw InputError("export: the flight float path differs from the trainer by " +
                     std::to_string(r.float_errors.max_error) + " (> 1e-5); not written");
  }
  if (arith == FlightArith::kFixed && !(r.fixed_errors.max_error <= o.fixed_tolerance)) {
    throw InputError("export: float->fixed action error " + std::to_string(r.fixed_errors.max_error) + " > " +
                     std::to_string(o.fixed_tolerance) + "; not written");
  }
  // The flight module's own acceptance (finite weights and normalisation, shapes,
  // content hash) before anything is written: NaN must never reach a header or a blob.
  (void)parse_weight_blob(weight_blob_bytes(*r.f32), o.checkpoint + " (exported weights)");
  write_exports(o, ck, r);
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a trained policy as a flight weight header, a weight blob file and/or an ONNX graph");
  cmd->add_option("--checkpoint", opt->checkpoint, "Training checkpoint (OUT/checkpoint.bin of pinpoint train)")
      ->required();
  cmd->add_option("--out", opt->out, "Output header, e.g. flight/generated/shipped_weights.hpp");
  cmd->add_option("--blob", opt->blob,
                  "Also write the float weight blob (raw WeightBlobF32 bytes) for pinpoint eval --weights");
  cmd->add_option("--onnx", opt->onnx,
                  "Also write the flight network as an ONNX graph of one step (opset 13; docs/python.md)");
  cmd->add_option("--arith", opt->arith, "Arithmetic checked before writing: float or fixed")->capture_default_str();
  cmd->add_option("--episodes", opt->episodes, "Recorded deterministic episodes for the checks")->capture_default_str();
  cmd->add_option("--fixed-tolerance", opt->fixed_tolerance, "Largest accepted float->fixed action error")
      ->capture_default_str();
  cmd->callback([opt]() { run_export(*opt); });
}

}  // namespace pinpoint

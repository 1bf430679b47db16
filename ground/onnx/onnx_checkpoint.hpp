// ground/onnx/onnx_checkpoint.hpp - a trainer checkpoint (image mode) to the ONNX graph
// of its flight network (policy_graph.hpp), and such a graph back to a checkpoint that
// `pinpoint export` turns into a flight header.
//
// Our graphs also carry in metadata_props what a checkpoint holds besides the network
// (pinpoint.train_toml, pinpoint.config_toml, pinpoint.seed, pinpoint.updates,
// pinpoint.episodes, pinpoint.env_steps, pinpoint.wall_s, pinpoint.warmed_up), so an
// export -> import round trip gives a checkpoint whose flight header is byte-identical.
// A graph without them (PyTorch's) gets the defaults: [train] of an image-mode run with
// the context inputs when vec.weight is [16, 8], the world's embedded defaults (or
// `config_path`), seed 0, counters 0.
//
// What the import cannot restore: the critic, the Gaussian head's log-std, the auxiliary
// head and Adam's moments are not in the graph (they are the new agent's initial ones:
// the checkpoint flies and exports, and training from it starts those afresh); the input
// statistics are replaced by ones of count 1 that freeze to exactly the graph's offsets
// and scales.
#pragma once

#include <optional>
#include <string>

#include "ground/train/checkpoint.hpp"

namespace pinpoint::onnx {

// The ONNX bytes of the checkpoint's flight network. Throws InputError (naming `source`)
// for a state-mode or feed-forward checkpoint: neither is the flight network.
std::string checkpoint_onnx(const train::Checkpoint& ck, const std::string& source);

struct ImportOptions {
  std::optional<std::string> frame_norm;   // "none" / "standardise": required without the metadata
  std::optional<std::string> config_path;  // the world's configuration (TOML) over the metadata's
};

// The checkpoint of a policy graph (read_policy_model's checks, then the fit into the
// trainer: frame normalisation, context width, representable input scales).
train::Checkpoint checkpoint_from_onnx(const std::string& bytes, const std::string& source,
                                       const ImportOptions& options);

}  // namespace pinpoint::onnx

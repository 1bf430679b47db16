// The weights the rig, the main job and `pinpoint eval --guidance policy` fly: one
// place to say which generated header is shipped. ppo_image_residual_seed2.hpp is the
// image-mode policy of the recorded run docs/results/runs/image_residual_s2/
// (configs/train_image_residual.toml, seed 2: DAgger from the probing teacher, which opens
// every descent with a 1 s full-thrust vertical burn and acts on an engine failure once it
// shows, with the auxiliary state and failure heads and the asymmetric critic, across the
// operating envelope with every sun of the grid drawn equally often and a 0.5 % altimeter
// scale error, every frame standardised by the flight module, the network told its
// previous command, the sun direction and the vertical acceleration residual (weight
// format 6); the checkpoint `pinpoint select` picked on three validation worlds, with its
// state read-out fitted by `pinpoint readout`), written by (tools/train_shipped.sh --install)
//   pinpoint export --checkpoint docs/results/runs/image_residual_s2/readout/readout.bin --out flight/generated/ppo_image_residual_seed2.hpp --arith fixed
// ctest shipped_header_reexport checks that this command reproduces the header.
// The policy that shipped before it (ppo_image_context_nodes_seed2.hpp,
// docs/results/runs/image_context_nodes_s2/, told no residual; ctest
// previous_header_reexport), the ones before that (ppo_image_context_seed1.hpp and
// ppo_image_envelope_seed1.hpp, taught by ZEM/ZEV blind to the failure and told no
// context) and the seeded random-weight header (random_seed1.hpp) stay for comparison and
// the module's tests.
#pragma once

#include "ppo_image_residual_seed2.hpp"

namespace pinpoint::flight::shipped {
inline constexpr const char* kName = "ppo_image_residual_seed2";
inline constexpr const WeightBlobF32& kWeightsF32 = generated::ppo_image_residual_seed2::kWeightsF32;
inline constexpr const WeightBlobQ15& kWeightsQ15 = generated::ppo_image_residual_seed2::kWeightsQ15;
}  // namespace pinpoint::flight::shipped

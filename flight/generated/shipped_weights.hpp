// The weights the rig, the main job and `pinpoint eval --guidance policy` fly: one
// place to say which generated header is shipped. ppo_image_hold_sat_bias1_seed2.hpp is
// the image-mode policy of the recorded run docs/results/runs/image_hold_sat_bias1_s2/
// (configs/train_image_hold_sat_bias1.toml, seed 2: DAgger from the probing lean teacher
// with the terminal hold - a 1 s full-thrust vertical burn first, acting on an engine
// failure once it shows, ZEM/ZEV's time to go of least propellant, the target's 1 m/s
// descent below 5 m - its labels saturated to the thrust its command delivers, half the
// training episodes with a vertical failure, with the auxiliary state and failure heads
// and the asymmetric critic, across the operating envelope with every sun of the grid
// drawn equally often and an altimeter scale error of N(0, 1 %), every frame
// standardised by the flight module, the network told its previous command, the sun
// direction, the vertical acceleration residual and the terminal altitude (weight format
// 7); the checkpoint `pinpoint select` picked on three validation worlds, with its state
// read-out fitted by `pinpoint readout`), written by (tools/train_shipped.sh --install)
//   pinpoint export --checkpoint docs/results/runs/image_hold_sat_bias1_s2/readout/readout.bin --out flight/generated/ppo_image_hold_sat_bias1_seed2.hpp --arith fixed
// ctest shipped_header_reexport checks that this command reproduces the header.
// The policy that shipped before it (ppo_image_hold_sat_seed2.hpp,
// docs/results/runs/image_hold_sat_s2/, the same recipe with the scale error at
// N(0, 0.5 %); ctest previous_header_reexport), the ones before that
// (ppo_image_residual_seed2.hpp, taught by the probing teacher without the lean time to
// go, the hold or saturated labels, told no terminal altitude;
// ppo_image_context_nodes_seed2.hpp, told no residual; ppo_image_context_seed1.hpp and
// ppo_image_envelope_seed1.hpp, taught by ZEM/ZEV blind to the failure) and the seeded
// random-weight header (random_seed1.hpp) stay for comparison and the module's tests.
#pragma once

#include "ppo_image_hold_sat_bias1_seed2.hpp"

namespace pinpoint::flight::shipped {
inline constexpr const char* kName = "ppo_image_hold_sat_bias1_seed2";
inline constexpr const WeightBlobF32& kWeightsF32 = generated::ppo_image_hold_sat_bias1_seed2::kWeightsF32;
inline constexpr const WeightBlobQ15& kWeightsQ15 = generated::ppo_image_hold_sat_bias1_seed2::kWeightsQ15;
}  // namespace pinpoint::flight::shipped

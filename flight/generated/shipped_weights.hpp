// The weights the rig, the main job and `pinpoint eval --guidance policy` fly: one
// place to say which generated header is shipped. ppo_image_seed1.hpp is the image-mode
// policy of the recorded run docs/results/runs/image/ (configs/train_image.toml, seed 1,
// 88 min; its best evaluation, update 2950), written by
//   pinpoint export --checkpoint DIR/best.bin --out flight/generated/ppo_image_seed1.hpp --arith fixed
// The seeded random-weight header (random_seed1.hpp) stays for the flight module's tests.
#pragma once

#include "ppo_image_seed1.hpp"

namespace pinpoint::flight::shipped {
inline constexpr const char* kName = "ppo_image_seed1";
inline constexpr const WeightBlobF32& kWeightsF32 = generated::ppo_image_seed1::kWeightsF32;
inline constexpr const WeightBlobQ15& kWeightsQ15 = generated::ppo_image_seed1::kWeightsQ15;
}  // namespace pinpoint::flight::shipped

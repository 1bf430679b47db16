// The weights the rig, the main job and `pinpoint eval --guidance policy` fly: one
// place to say which generated header is shipped. Until the trainer has produced a
// policy, this is the seeded random-weight header (`pinpoint weights --random --seed 1`).
#pragma once

#include "random_seed1.hpp"

namespace pinpoint::flight::shipped {
inline constexpr const char* kName = "random_seed1";
inline constexpr const WeightBlobF32& kWeightsF32 = generated::random_seed1::kWeightsF32;
inline constexpr const WeightBlobQ15& kWeightsQ15 = generated::random_seed1::kWeightsQ15;
}  // namespace pinpoint::flight::shipped

// ground/nn/flight_blob.hpp - the trainer's policy parameters as a flight weight blob,
// and the flight module's input normalisation applied on the ground side.
#pragma once

#include "ground/nn/policy_net.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::nn {

// Copies every policy parameter into `blob` (flight layout, weights.hpp), sets `norm`,
// stamps version/arithmetic/shape/exponents and the content hash (finalise_blob).
void to_flight_blob(const PolicyNet<float>& net, const pinpoint::flight::Normalisation& norm,
                    pinpoint::flight::WeightBlobF32& blob);

// The inverse (for tests and for starting the trainer from a header's weights).
void from_flight_blob(const pinpoint::flight::WeightBlobF32& blob, PolicyNet<float>& net);

// u = (raw - offset) * scale in float, exactly as flight/policy.hpp evaluates it.
// pixels: kImagePixels floats (row-major); writes one column of image_u / vec_u.
void normalise_policy_inputs(const pinpoint::flight::Normalisation& norm, const float* pixels,
                             float altitude_m, float vz_mps, float* image_u, float* vec_u);

}  // namespace pinpoint::nn

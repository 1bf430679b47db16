// ground/nn/flight_blob.hpp - the trainer's policy parameters as a flight weight blob.
// (The input normalisation is the flight module's own, flight::normalise_inputs.)
#pragma once

#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::nn {

// Copies every policy parameter into `blob` (flight layout, weights.hpp), sets `norm`,
// stamps version/arithmetic/shape/exponents and the content hash (finalise_blob).
void to_flight_blob(const PolicyNet<float>& net, const pinpoint::flight::Normalisation& norm,
                    pinpoint::flight::WeightBlobF32& blob);

// The state read-out (ground/train/readout.hpp: Mlp {kGruHidden, kEstimateHidden,
// kEstimateOutputs}) into est1/est2 with estimate = 1, and the hash restamped.
void put_readout(const Mlp<float>& readout, pinpoint::flight::WeightBlobF32& blob);

// The inverse (for tests and for starting the trainer from a header's weights); false
// when the blob has non-zero weights in columns the network has no room for (a blob that
// uses the context read into a network without it).
[[nodiscard]] bool from_flight_blob(const pinpoint::flight::WeightBlobF32& blob, PolicyNet<float>& net);

}  // namespace pinpoint::nn

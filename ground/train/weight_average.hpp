// Weight averaging of one run's checkpoints (Polyak averaging; stochastic weight averaging,
// Izmailov et al. 2018): the mean of the policy and critic parameters of checkpoints taken
// late in a run, where the learning rate is small and they lie near one another. A
// policy picked from single checkpoints swings between them in what it generalises to
// (the sun envelope, docs/results.md); the mean is one candidate more for `select`.
#pragma once
#include <string>
#include <vector>

#include "ground/train/checkpoint.hpp"

namespace pinpoint::train {

// The input statistics keep running during training, so checkpoints of one run normalise
// their inputs a little differently; the average takes the latest one's. The largest
// shift of the policy's input normalisation allowed, against the latest's standard
// deviation (offset) or scale: 1 %. (The critic, which does not fly, is averaged under
// the latest's statistics unchecked: a run resumed from an average re-fits it.)
inline constexpr double kMaxNormalisationShift = 0.01;

struct WeightAverage {
  Checkpoint checkpoint;
  double normalisation_shift = 0.0;  // the largest shift met (see above)
};

// The mean of the checkpoints' parameters (summed in double, in the order given), with
// everything else of the one with the most updates; its state read-out is dropped (it was
// fitted to another policy). InputError naming the source when the list is empty or a
// checkpoint is not of the same run (mode, world and [train] configuration, seed,
// parameter count) or normalises its inputs more than kMaxNormalisationShift apart from
// the latest (weights under other input normalisations do not average).
WeightAverage average_checkpoints(const std::vector<Checkpoint>& cks, const std::vector<std::string>& sources);

}  // namespace pinpoint::train

// ground/train/collection_wire.hpp - a rollout (Collection) as bytes between the
// processes of a training run, and the rollout of a whole update from every rank's share:
// `mpirun -np N pinpoint train` has each rank collect the contiguous share rank_share()
// of an update's episodes and joins the pieces in rank order, which is episode order, so
// every rank holds the Collection one process would have collected, bit for bit (the
// storage, episode records, raw inputs of the running statistics, aux bands). Same
// binary on every rank: the bytes never leave the run.
#pragma once

#include <string>

#include "common/processes.hpp"
#include "ground/train/collector.hpp"

namespace pinpoint::train {

std::string pack_collection(const Collection& c);
// Appends the rollout of `bytes` to `out` (storage, episodes, raw inputs, aux episodes,
// teacher count, render/inference times); out.aux is left to the caller (join_shares).
void unpack_collection(const std::string& bytes, Collection& out);

// Collective: episodes first .. first + count - 1 of `family`, each rank collecting its
// share with `collector`, joined on every rank; timing.wall_s is this rank's wall time of
// the whole (collection and exchange).
Collection collect_shared(Processes& processes, Collector& collector, const Agent& agent, std::uint64_t seed,
                          std::uint64_t family, std::int64_t first, int count, const CollectOptions& options);

}  // namespace pinpoint::train

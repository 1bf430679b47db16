// sim/record_wire.hpp - episode records as bytes between the processes of one run
// (common/processes.hpp): how `mpirun -np N pinpoint eval` brings every rank's share of
// a batch to rank 0. Every field goes by its bits (doubles exactly, NaN included), so the
// gathered records are the ones a single process computes. Same binary on every rank:
// native byte order, no versioning (the bytes never leave the run).
#pragma once

#include <string>
#include <vector>

#include "common/processes.hpp"
#include "sim/environment.hpp"

namespace pinpoint {

std::string pack_records(const std::vector<EpisodeRecord>& records);
// Appends the records of `bytes` (what pack_records made) to `out`.
void unpack_records(const std::string& bytes, std::vector<EpisodeRecord>& out);
// Collective: every rank's records joined in rank order (each rank flies a contiguous
// share, rank_share, so that is episode order), on every rank.
std::vector<EpisodeRecord> gather_records(Processes& processes, const std::vector<EpisodeRecord>& mine);

}  // namespace pinpoint

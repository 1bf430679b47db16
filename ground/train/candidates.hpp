// ground/train/candidates.hpp - the checkpoints a training run keeps for its final pick.
// One evaluation of 40 episodes is a noisy score (neighbouring evaluations of one run swing
// between 0 % and 95 % landed), so best.bin alone is a lucky draw as often as a good
// policy. The run keeps the checkpoints of its keep_candidates best-scoring evaluations as
// DIR/candidate_<update>.bin; pinpoint select flies each on validation episodes and picks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pinpoint::train {

struct ScoredUpdate {
  std::int64_t update = 0;
  double score = 0.0;  // eval_score: lower is better
};

// The updates of the k lowest scores (a tie goes to the earlier update), in update order.
std::vector<std::int64_t> top_candidates(const std::vector<ScoredUpdate>& scored, int k);

// "candidate_<update>.bin", and the update a file name of that form names (-1 if none).
std::string candidate_name(std::int64_t update);
std::int64_t candidate_update(const std::string& file_name);

// The updates of the candidate files in dir, ascending.
std::vector<std::int64_t> candidate_updates(const std::string& dir);

// Removes the candidate files in dir (and the temporaries of atomic writes of them left by
// a dead process) whose update is not in keep. Only names of candidate_name's form are
// ever touched. InputError naming the file if one cannot be removed.
void prune_candidates(const std::string& dir, const std::vector<std::int64_t>& keep);

}  // namespace pinpoint::train

// app/checkpoint_selection.hpp - the final pick of a training run: its candidate
// checkpoints (ground/train/candidates.hpp), the last one and best.bin, each flown through
// the flight module on validation episodes of one or more worlds (the run's own, with its
// operating envelope, and the embedded defaults a user flies), ranked by the trainer's
// evaluation score over all their episodes. The validation seed must differ from the one
// the results are reported on (docs/results.md reports --seed 1; the default here is 2).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/world_cache.hpp"
#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint {

struct SelectionWorld {
  std::string name;  // "run", "defaults" or a TOML path: what selection.csv calls it
  Config config;
};

struct SelectionOptions {
  std::int64_t episodes = 100;  // per world
  std::uint64_t seed = 2;
  int threads = 0;
  std::string arith = "float";
  // Called after each finished episode: what is being flown, and the episodes of the whole
  // selection (every file on every world) done and in all.
  std::function<void(const std::string& what, std::size_t done, std::size_t total)> progress;
};

struct CandidateRow {
  std::string file;
  std::string world;  // a world's name, or "all" (every world's episodes together)
  Summary summary;
  double score = 0.0;  // train::eval_score(pos mean, vel mean, success rate): lower is better
};

struct Selection {
  std::vector<CandidateRow> rows;  // per candidate: one row per world, then "all"
  std::size_t pick = 0;            // index into the files given: the lowest "all" score
};

// The candidates of run folder dir: candidate_<update>.bin, best.bin and checkpoint.bin
// (those present, in that order; best.bin or checkpoint.bin left out when it is a byte copy
// of one before it). InputError naming dir if it holds none.
std::vector<std::string> run_candidates(const std::string& dir);

// Flies every file on every world's episodes (the same scenarios and noise for each file).
// InputError naming the file for one the flight module cannot fly. The worlds come from
// `cache` (each built once for all files).
Selection select_checkpoint(const std::vector<std::string>& files, const std::vector<SelectionWorld>& worlds,
                            const SelectionOptions& options, WorldCache& cache);

// selection.csv: file,world,episodes,success_rate,pos_err_mean_m,pos_err_max_m,
// vel_err_mean_mps,fuel_mean_kg,score,picked.
std::string selection_csv(const Selection& selection);

}  // namespace pinpoint

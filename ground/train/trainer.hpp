// ground/train/trainer.hpp - the training loop:
//   [warm-up: one rollout that only seeds the running statistics]
//   per update u: collect episodes u*E .. u*E+E-1 (frozen statistics) -> add the rollout to
//   the running statistics -> PPO update -> checkpoint (atomic) -> row of DIR/train.csv
//   (atomic rewrite) -> on_update callback (the CLI's progress line).
// A run killed at any point and continued with resume() reproduces the rows and the
// parameters of an uninterrupted run bit for bit (wall-time columns aside; they are the
// last six of train.csv). On resume, rows after the checkpoint's update are dropped.
//
// train.csv and eval.csv (every eval_every updates; best.bin is the checkpoint of the
// best-scoring evaluation so far, candidate_<update>.bin those of the keep_candidates
// best, candidates.hpp; resume keeps them): their columns are stated once, in the
// column tables of trainer.cpp (train_csv / eval_csv: name and value of each), from which
// the headers below, the rows and the resume's lookups are made. train.csv holds the
// update's rollout outcomes, the PPO diagnostics, the privileged-training columns, the
// auxiliary head's r, v errors per altitude band of collector.hpp (nan without a head or
// without steps in the band), and last the time split (steps_per_s, wall_s, rollout_s,
// render_s, inference_s, update_s); eval.csv the evaluation's outcomes, the same band
// errors, score and best.
//
// Processes (common/processes.hpp; `mpirun -np N pinpoint train`): every rank runs this
// loop on the same state. Each collection (warm-up, rollouts, evaluations) is split over
// the ranks by episode and joined (collection_wire.hpp), every minibatch's shards over the
// ranks (ppo/shard_exchange.hpp), so every rank holds the same parameters after each
// update, and they are those of one process with the same update_shards (>= N). Rank 0
// alone writes the files and calls on_update / on_eval; it also decides when the budget
// is spent, for every rank.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/processes.hpp"
#include "ground/train/agent.hpp"
#include "ground/train/candidates.hpp"
#include "ground/train/checkpoint.hpp"
#include "ground/train/collector.hpp"
#include "ground/train/train_config.hpp"
#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint::train {

inline constexpr std::uint64_t kWarmupFamily = 0x7761726dULL;  // "warm"
inline constexpr std::uint64_t kTrainFamily = 0x74726169ULL;   // "trai"
inline constexpr std::uint64_t kEvalFamily = 0x6576616cULL;    // "eval"
const std::string& train_csv_header();
const std::string& eval_csv_header();
inline constexpr int kTimingColumns = 6;

struct Budget {
  std::int64_t updates = -1;  // stop when this many updates are done in total (< 0: none)
  double minutes = -1.0;      // wall-time budget of this session (< 0: none)
};

struct UpdateRow {
  std::int64_t update = 0;  // 1-based: updates done after this one
  std::int64_t episodes = 0, env_steps = 0;
  double mean_return = 0, pos_mean = 0, pos_max = 0, vel_mean = 0, vel_max = 0, fuel_mean = 0, success = 0;
  int out_of_terrain = 0;
  ppo::UpdateDiagnostics diag;
  double lr = 0;
  double teacher_share = 0, imitation_coef = 0;
  int teacher_episodes = 0;
  AuxBands aux;
  double steps_per_s = 0, wall_s = 0, rollout_s = 0, render_s = 0, inference_s = 0, update_s = 0;
  std::string csv() const;
};

// One deterministic evaluation (DIR/eval.csv): episodes 0 .. eval_episodes-1 of the eval
// family, flown with the policy mean. score = eval_score (lower is better).
struct EvalRow {
  std::int64_t update = 0, episodes = 0, env_steps = 0;
  double wall_s = 0, pos_mean = 0, pos_max = 0, vel_mean = 0, vel_max = 0, fuel_mean = 0, success = 0, score = 0;
  AuxBands aux;
  bool best = false;
  std::string csv() const;
};

// The evaluation score that picks best.bin: mean ||r_f|| [m] + mean ||v_f - v_target||
// [m/s] + kMissedLandingScore x the share of episodes that did not land (r < r_lim,
// v < v_lim). Why the last term: a policy that hovers a metre above the target until the
// time limit has small terminal errors and never lands; errors alone ranked it first.
inline constexpr double kMissedLandingScore = 1000.0;
inline double eval_score(double pos_mean_m, double vel_mean_mps, double success_rate) {
  return pos_mean_m + vel_mean_mps + kMissedLandingScore * (1.0 - success_rate);
}

// Means and maxima of one collection's terminal records (train.csv and eval.csv rows,
// pinpoint diagnose): the one place they are summed.
struct EpisodeStats {
  double mean_return = 0, pos_mean = 0, pos_max = 0, vel_mean = 0, vel_max = 0, fuel_mean = 0, success = 0;
  int out_of_terrain = 0;
};
EpisodeStats episode_stats(const std::vector<EpisodeOutcome>& episodes);

using FactoryMaker = std::function<EnvironmentFactory(const Config&)>;

class Trainer {
 public:
  // A fresh run into out_dir (created): writes config.toml, train.toml and the CSV header.
  // processes: null for this process alone.
  Trainer(const Config& config, const TrainConfig& tc, std::uint64_t seed, std::string out_dir,
          const EnvironmentFactory& make_env, Processes* processes = nullptr);
  // Continues the run in out_dir from out_dir/checkpoint.bin (its configuration and seed).
  // threads > 0 overrides the worker count (results do not depend on it).
  // The teacher named by tc.teacher ("zemzev" or a state-mode checkpoint path; empty
  // factory for "none"); InputError naming the file for a checkpoint that is not state mode.
  static GuidanceFactory make_teacher(const TrainConfig& tc, const Config& config);
  static std::unique_ptr<Trainer> resume(const std::string& out_dir, const FactoryMaker& make_factory, int threads = 0,
                                         Processes* processes = nullptr);

  void run(const Budget& budget, const std::function<void(const UpdateRow&)>& on_update = {},
           const std::function<void(const EvalRow&)>& on_eval = {});
  // The deterministic evaluation of the current policy (what run() does every eval_every).
  EvalRow evaluate();

  Agent& agent() { return *agent_; }
  const Config& config() const { return config_; }
  const TrainConfig& train_config() const { return tc_; }
  std::uint64_t seed() const { return seed_; }
  std::int64_t updates() const { return updates_; }
  std::string checkpoint_path() const;
  std::string csv_path() const;
  std::string eval_csv_path() const;
  std::string best_path() const;
  // The checkpoint of the current state (what run() writes after every update).
  Checkpoint checkpoint();

 private:
  // Throws InputError naming the update and the first non-finite loss or parameter.
  void check_finite(const ppo::UpdateDiagnostics& d, std::int64_t update) const;
  // Records (fresh) or checks (resume) the teacher checkpoint's checksum.
  void check_teacher_file(bool fresh);
  Trainer(const Config& config, const TrainConfig& tc, std::uint64_t seed, std::string out_dir,
          const EnvironmentFactory& make_env, bool fresh, Processes* processes);
  void warm_up();
  Collection collect(std::uint64_t family, std::int64_t first, int count, const CollectOptions& options);
  // Rank 0's decision, the same on every rank.
  bool agreed(bool rank0_says);
  // After an evaluation of this update: its checkpoint ck becomes a candidate file if its
  // score is among the keep_candidates best, and the files pushed out are removed.
  void keep_candidate(const Checkpoint& ck);
  void evaluate_and_keep(const std::function<void(const EvalRow&)>& on_eval);

  Config config_;
  TrainConfig tc_;
  std::uint64_t seed_;
  std::string dir_;
  std::unique_ptr<Agent> agent_;
  std::unique_ptr<Collector> collector_;
  std::int64_t updates_ = 0, episodes_ = 0, env_steps_ = 0;
  double wall_s_ = 0.0;
  bool warmed_up_ = false;
  std::string csv_, eval_csv_;
  double best_score_ = 1e300;
  std::vector<ScoredUpdate> scores_;  // every evaluation so far (eval.csv)
  SingleProcess alone_;
  Processes* procs_;
};

}  // namespace pinpoint::train

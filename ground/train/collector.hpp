// ground/train/collector.hpp - rollout collection in worker threads.
//
// Each worker owns its Environment (from the EnvironmentFactory) and its own copy of the
// forward pass (policy, head, critic; refreshed from the Agent before each rollout).
// Episodes are dealt to workers in fixed contiguous blocks, and every episode draws all
// its randomness from its own streams under (seed, stream family, episode index g):
//   scenario  sample_scenario(config, Rng(derive_seed(derive_seed(seed, kScenarioStream), g)), g)
//   noise     derive_seed(derive_seed(seed, kNoiseStream), g)   (sensor noise, Environment::reset)
//   actions   Rng(derive_seed(derive_seed(seed, kActionStream), g)) (the worker's generator,
//             reseeded per episode; Gaussian head samples)
// (`seed` above stands for derive_seed(seed, family): the warm-up, the training rollouts
// and the export recordings use different families) and the worker outputs are joined in worker (= episode) order, so a rollout depends on
// the seed and the episode indices only (not on the thread count or the scheduling).
//
// Per step the storage receives what ppo::RolloutStorage needs: normalised policy inputs
// (image mode: image + altitude/vz; state mode: the state in the image slot), normalised
// critic inputs, the GRU hidden state the step started from, the sampled action, its
// log-probability, the critic value, and the reward split into shaping and terminal.
// The raw inputs are kept too, for the running statistics.
//
// Actions map to thrust with the flight module's own action_to_thrust (thrust.hpp). The
// inputs, their normalisation and the thrust mapping are policy_inputs.hpp, shared with
// AgentGuidance (agent_guidance.hpp), which flies a policy the same way behind sim's
// Guidance interface.
// An episode that flies past the terrain edge is ended by the environment (violation
// off_terrain) and counted in EpisodeOutcome::out_of_terrain.
//
// Privileged training (CollectOptions): with a teacher (set_teacher, one Guidance per
// worker, reset per episode and stepped on every observation so that a recurrent teacher
// follows the trajectory), every step is labelled with the teacher's action a* = T/Tmax
// on the true state; in imitation episodes the teacher flies with probability
// teacher_share (drawn per episode from its own stream under (seed, family, g)), else the
// student's mean, plus N(0, imitation_noise^2) from the action stream. The student's
// forward pass runs on every step either way (its hidden states are the stored ones). Each
// step also stores the auxiliary targets (true r, v scaled, ppo_loss.hpp); with an aux
// head the collection reports its r, v errors per altitude band (AuxBands).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ground/ppo/rollout.hpp"
#include "ground/train/agent.hpp"
#include "pinpoint/flight/policy.hpp"
#include "sim/environment.hpp"
#include "sim/guidance.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint::train {

inline constexpr std::uint64_t kScenarioStream = 0x7363656eULL;     // "scen"
inline constexpr std::uint64_t kNoiseStream = 0x6e6f6973ULL;        // "nois"
inline constexpr std::uint64_t kActionStream = 0x61637469ULL;       // "acti"
inline constexpr std::uint64_t kTeacherStream = 0x74656163ULL;      // "teac"
inline constexpr std::uint64_t kHardFailureStream = 0x68617264ULL;  // "hard"

// The auxiliary head's errors are kept per 100 m bin of height z above the target
// (bin k: [100 k, 100 (k + 1)), the last one open), and reported in train.csv / eval.csv
// per band: [0, 100), [100, 500), [500, 1000), [1000, 2000), [2000, inf).
inline constexpr int kAuxBins = 30;
inline constexpr double kAuxBinM = 100.0;
inline constexpr int kAuxBands = 5;
inline constexpr int kAuxBandFirstBin[kAuxBands + 1] = {0, 1, 5, 10, 20, kAuxBins};
int aux_bin(double z_m);
int aux_band(double z_m);

// The failure read-out of a head that regresses it ([train] aux_failure), per time since
// the episode's start (bins of kFailureIdStartS: lower edges, the last one open), over
// the steps of episodes with a failure: how often the largest of the three axis outputs
// is the failed axis, and the mean |factor_hat - factor|.
inline constexpr int kFailureIdBins = 7;
inline constexpr double kFailureIdStartS[kFailureIdBins] = {0.0, 2.0, 5.0, 10.0, 20.0, 40.0, 80.0};
struct FailureId {
  double n[kFailureIdBins] = {};
  double axis_right[kFailureIdBins] = {};
  double factor_abs_err[kFailureIdBins] = {};
  void add(const FailureId& o);
  void add_step(double t_s, bool axis_right_now, double factor_abs_err_now);
};

struct AuxBands {
  FailureId failure;  // empty unless the head regresses the failure
  double n[kAuxBins] = {};
  double pos_sq[kAuxBins] = {};  // sum of ||r_hat - r||^2 [m^2]
  double vel_sq[kAuxBins] = {};  // sum of ||v_hat - v||^2 [(m/s)^2]
  void add(const AuxBands& o);
  void add_step(double z_m, double pos_sq_m2, double vel_sq_m2ps2);
  // RMS errors per band / per bin (NaN when empty).
  double pos_rmse(int band) const;
  double vel_rmse(int band) const;
  double bin_pos_rmse(int bin) const;
  double bin_vel_rmse(int bin) const;
};

// CSV, one row per bin with steps: z_lo_m,z_hi_m,steps,pos_rmse_m,vel_rmse_mps; with
// `beside`, its RMS errors on the same bins follow as aux_pos_rmse_m,aux_vel_rmse_mps.
std::string aux_bins_csv(const AuxBands& a, const AuxBands* beside = nullptr);

struct CollectOptions {
  bool deterministic = false;  // policy mean, no teacher, no noise (evaluation)
  bool imitation = false;      // imitation episodes (see above); else PPO sampling
  double teacher_share = 0.0;
  double imitation_noise = 0.0;
  bool saturate_labels = false;     // TrainConfig::saturate_labels
  double hard_failure_share = 0.0;  // TrainConfig::hard_failure_share (not with deterministic)
  bool keep_hidden = false;         // Collection::hidden gets every step's new GRU state
};

struct EpisodeOutcome {
  EpisodeRecord record;
  bool out_of_terrain = false;
};

struct CollectTiming {
  double wall_s = 0.0;       // the whole collection
  double render_s = 0.0;     // sum over workers of sensor measure() time
  double inference_s = 0.0;  // sum over workers of policy + critic forward and sampling
};

struct Collection {
  Collection(int pixels, int critic_inputs) : storage(pixels, critic_inputs, pinpoint::flight::kGruHidden) {}
  ppo::RolloutStorage storage;
  std::vector<EpisodeOutcome> episodes;
  std::vector<float> raw_pixels, raw_vec, raw_state, raw_critic;  // per step, episode order
  CollectTiming timing;
  // Filled when the agent has an aux head: per episode, and their sum in episode order
  // (so that it does not depend on the worker count).
  std::vector<AuxBands> aux_episodes;
  AuxBands aux;
  // With CollectOptions::keep_hidden: the GRU state each step ended in (kGruHidden floats
  // per step, in step order: the state read-out's input, readout.hpp).
  std::vector<float> hidden;
  int teacher_episodes = 0;
  long steps() const { return storage.steps(); }
};

// One recorded step of a deterministic flight (for the export checks).
struct RecordedStep {
  FlightInputs inputs;
  pinpoint::flight::PolicyContext context;  // the context the trainer gave the network
  std::int64_t t_us;
  std::int64_t frame_t_us;
  float mean[3];  // the trainer's deterministic action
};
using RecordedEpisode = std::vector<RecordedStep>;

class Collector {
 public:
  // reward_scale multiplies the stored rewards (TrainConfig::reward_scale); the episode
  // records keep the environment's own.
  Collector(const Config& config, const EnvironmentFactory& make_env, Mode mode, int threads,
            double reward_scale = 1.0);
  // The privileged teacher (one instance per worker); an empty factory removes it.
  void set_teacher(const GuidanceFactory& make_teacher);
  bool has_teacher() const { return has_teacher_; }
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  // Episodes g = first .. first + count - 1 of stream family `family` under `seed`.
  // deterministic: actions are the policy mean (no sampling; logp left 0).
  Collection collect(const Agent& agent, std::uint64_t seed, std::uint64_t family, std::int64_t first, int count,
                     bool deterministic = false);
  Collection collect(const Agent& agent, std::uint64_t seed, std::uint64_t family, std::int64_t first, int count,
                     const CollectOptions& options);
  // Deterministic flights of episodes first .. first + count - 1, recorded step by step.
  std::vector<RecordedEpisode> record(const Agent& agent, std::uint64_t seed, std::uint64_t family, std::int64_t first,
                                      int count);
  int threads() const { return static_cast<int>(workers_.size()); }
  Mode mode() const { return mode_; }
  // Policy input rows per step: kImagePixels (image) or kStateInputs (state).
  int pixels() const;

  struct Worker;

 private:
  void load_agent(Worker& w, const Agent& agent, int critic_inputs) const;
  static void merge_worker(Collection& c, Worker& w);
  Config config_;
  Mode mode_;
  double reward_scale_ = 1.0;
  bool recording_ = false;
  bool has_teacher_ = false;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace pinpoint::train

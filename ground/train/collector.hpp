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
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ground/ppo/rollout.hpp"
#include "ground/train/agent.hpp"
#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint::train {

inline constexpr std::uint64_t kScenarioStream = 0x7363656eULL;  // "scen"
inline constexpr std::uint64_t kNoiseStream = 0x6e6f6973ULL;     // "nois"
inline constexpr std::uint64_t kActionStream = 0x61637469ULL;    // "acti"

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
  explicit Collection(int pixels) : storage(pixels, kCriticInputs, pinpoint::flight::kGruHidden) {}
  ppo::RolloutStorage storage;
  std::vector<EpisodeOutcome> episodes;
  std::vector<float> raw_pixels, raw_vec, raw_state, raw_critic;  // per step, episode order
  CollectTiming timing;
  long steps() const { return storage.steps(); }
};

// One recorded step of a deterministic flight (for the export checks).
struct RecordedStep {
  FlightInputs inputs;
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
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  // Episodes g = first .. first + count - 1 of stream family `family` under `seed`.
  // deterministic: actions are the policy mean (no sampling; logp left 0).
  Collection collect(const Agent& agent, std::uint64_t seed, std::uint64_t family, std::int64_t first, int count,
                     bool deterministic = false);
  // Deterministic flights of episodes first .. first + count - 1, recorded step by step.
  std::vector<RecordedEpisode> record(const Agent& agent, std::uint64_t seed, std::uint64_t family,
                                      std::int64_t first, int count);
  int threads() const { return static_cast<int>(workers_.size()); }
  Mode mode() const { return mode_; }
  // Policy input rows per step: kImagePixels (image) or kStateInputs (state).
  int pixels() const;

  struct Worker;

 private:
  Config config_;
  Mode mode_;
  double reward_scale_ = 1.0;
  bool recording_ = false;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace pinpoint::train

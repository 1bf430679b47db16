// ground/train/agent.hpp - what learns, for one observation mode: the policy (the flight
// module's CNN-GRU in image mode, StatePolicyNet in state mode), the Gaussian head, the
// critic of spec section 5 (5 -> 60 -> 17 -> 5 -> 1, tanh), the running statistics of the
// policy and critic inputs, and the PPO updater (ppo::PpoUpdaterOf over the image
// policy or the state-mode policy).
//
// Randomness: parameters are initialised from Rng(derive_seed(seed, kInitStream)); the
// updater's minibatch shuffling is reseeded before every update from (seed, update
// index), so the generator state at an update boundary is a function of what the
// checkpoint stores (seed, update counter) and needs no state accessor.
#pragma once

#include <cstdint>
#include <memory>

#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "ground/ppo/gaussian.hpp"
#include "ground/ppo/ppo.hpp"
#include "ground/train/obs_adapter.hpp"
#include "ground/ppo/ppo.hpp"
#include "ground/ppo/normaliser.hpp"
#include "ground/train/state_policy.hpp"
#include "ground/train/train_config.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::train {

inline constexpr std::uint64_t kInitStream = 0x696e6974ULL;     // "init"
inline constexpr std::uint64_t kShuffleStream = 0x73687566ULL;  // "shuf"

// Offsets and scales of every input, frozen for one rollout: u = (raw - offset) * scale.
struct FrozenNormalisation {
  pinpoint::flight::Normalisation image{};  // image mode (the exported one)
  float state_offset[kStateInputs] = {};
  float state_scale[kStateInputs] = {};
  int critic_inputs = kCriticInputs;  // kCriticInputs (paper) or kCriticInputsMax (privileged)
  float critic_offset[kCriticInputsMax] = {};
  float critic_scale[kCriticInputsMax] = {};
};

class Agent {
 public:
  Agent(const TrainConfig& tc, std::uint64_t seed);
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  Mode mode() const { return mode_; }
  int critic_inputs() const { return critic_inputs_; }
  bool has_aux() const { return has_aux_; }
  // Runs one PPO update (advantages, epochs) on `rollout` with the loss terms' weights.
  ppo::UpdateDiagnostics update(ppo::RolloutStorage& rollout, std::int64_t update_index,
                                const ppo::UpdateTerms& terms = {});
  const nn::ParamList<float>& params() const;
  ppo::Adam& optimiser();
  double clip() const;
  void set_clip(double c);
  void set_lr(double lr);
  // Sets the Adam step count (checkpoint restore); the caller then writes the moments.
  void restore_adam_steps(std::int64_t steps);
  // Data-parallel update over processes (ppo::PpoUpdaterOf::set_processes).
  void set_processes(Processes* processes);

  FrozenNormalisation frozen() const;
  // Adds one rollout's raw inputs to the running statistics (episode order).
  void update_statistics(const std::vector<float>& raw_pixels, const std::vector<float>& raw_vec,
                         const std::vector<float>& raw_state, const std::vector<float>& raw_critic);

  nn::PolicyNet<float> image_policy;
  StatePolicyNet<float> state_policy;
  ppo::DiagGaussian<float> head;
  nn::Mlp<float> critic;
  // Auxiliary state head (training only, never exported): GRU outputs -> normalised r, v.
  nn::Dense<float> aux;
  ppo::RunningMeanVar image_stats{1};  // pooled over pixels (the blob has one pair)
  ppo::RunningMeanVar vec_stats{2};    // altitude, vertical velocity
  ppo::RunningMeanVar state_stats{kStateInputs};
  ppo::RunningMeanVar critic_stats;

 private:
  Mode mode_;
  int critic_inputs_;
  bool has_aux_;
  std::uint32_t frame_norm_;
  double altitude_norm_range_m_, altitude_norm_offset_m_;          // range 0: the running statistics
  double terminal_altitude_range_m_, terminal_altitude_offset_m_;  // range 0: no terminal input
  std::uint64_t seed_;
  ppo::PpoConfig ppo_config_;
  std::unique_ptr<ppo::PpoUpdater> image_updater_;
  std::unique_ptr<ppo::PpoUpdaterOf<StatePolicyNet<float>>> state_updater_;
};

}  // namespace pinpoint::train

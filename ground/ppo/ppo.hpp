// ground/ppo/ppo.hpp - the PPO updater (spec section 6): epochs over shuffled minibatches
// of 60-step windows, clipped objective with a clip parameter adapted towards a target
// KL, early stop of the epoch loop when the KL runs far past the target, value loss on
// the stored value targets, entropy bonus, advantage normalisation, gradient-norm
// clipping and Adam; policy (with its log-std) and critic learn concurrently (one loss,
// one optimiser).
//
// Adaptive clip (after every update, from the KL of its last epoch):
//   KL > clip_adapt_above * target: clip = max(clip / clip_adapt_factor, clip_min)
//   KL < target / clip_adapt_above: clip = min(clip * clip_adapt_factor, clip_max)
// Early stop: before each minibatch step the KL of that minibatch (old policy vs the
// current one) is measured; if it exceeds kl_stop_factor * target the step is skipped and
// the epoch loop ends.
#pragma once

#include <string>
#include <vector>

#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "ground/ppo/adam.hpp"
#include "ground/ppo/gaussian.hpp"
#include "ground/ppo/ppo_loss.hpp"
#include "ground/ppo/returns.hpp"
#include "ground/ppo/rollout.hpp"
#include "sim/rng.hpp"

namespace pinpoint::ppo {

struct PpoConfig {
  int epochs = 4;
  int minibatches = 4;
  int window = 60;                 // GRU unroll (spec: 60)
  double lr = 3e-4;
  AdamConfig adam{};
  double max_grad_norm = 0.5;      // <= 0: no clipping
  double clip_init = 0.2;
  bool adaptive_clip = true;
  double kl_target = 0.008;        // spec section 6
  double clip_min = 0.02;
  double clip_max = 0.3;
  double clip_adapt_above = 2.0;
  double clip_adapt_factor = 1.5;
  double kl_stop_factor = 4.0;     // <= 0: never stop early
  double value_coef = 0.5;
  double entropy_coef = 0.0;
  bool normalise_advantages = true;
  ReturnsConfig returns{};
  std::string validate() const;  // empty if valid
};

// Named diagnostics of one update (written as they are to train.csv).
struct UpdateDiagnostics {
  double policy_loss = 0.0;    // means over the minibatches of the last epoch run
  double value_loss = 0.0;
  double entropy = 0.0;
  double kl = 0.0;
  double clip_fraction = 0.0;
  double clip = 0.0;           // clip parameter used in this update
  double next_clip = 0.0;      // after adaptation
  double grad_norm = 0.0;      // mean pre-clipping gradient norm
  double explained_variance = 0.0;  // 1 - Var(R - V_old) / Var(R) over the rollout
  int epochs_run = 0;
  int minibatch_steps = 0;
  bool early_stopped = false;
  double log_std_mean = 0.0;
};

// The rule above, as a pure function.
double adapt_clip(const PpoConfig& c, double clip, double kl);

class PpoUpdater {
 public:
  PpoUpdater(nn::PolicyNet<float>& policy, DiagGaussian<float>& head, nn::Mlp<float>& critic,
             const PpoConfig& config, std::uint64_t seed);
  // Computes advantages/targets on `rollout` (modifies it) and runs the epochs.
  UpdateDiagnostics update(RolloutStorage& rollout);
  double clip() const { return clip_; }
  void set_clip(double c) { clip_ = c; }
  const nn::ParamList<float>& params() const { return params_; }
  Adam& optimiser() { return adam_; }
  Rng& rng() { return rng_; }

 private:
  nn::PolicyNet<float>& policy_;
  DiagGaussian<float>& head_;
  nn::Mlp<float>& critic_;
  PpoConfig c_;
  nn::ParamList<float> params_;
  Adam adam_;
  Rng rng_;
  double clip_;
  std::vector<WindowBatch<float>> batches_;
  PpoLossWork<float> work_;
};

}  // namespace pinpoint::ppo

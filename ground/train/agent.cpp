#include "ground/train/agent.hpp"

#include "ground/nn/init.hpp"
#include "common/error.hpp"

namespace pinpoint::train {

namespace {
int critic_input_count(const TrainConfig& tc) { return tc.privileged_critic() ? kCriticInputsMax : kCriticInputs; }
}  // namespace

Agent::Agent(const TrainConfig& tc, std::uint64_t seed)
    : image_policy(tc.recurrent, tc.context_inputs, tc.accel_residual_input, tc.terminal_altitude_range_m > 0.0),
      state_policy(tc.state_encoder_width, tc.recurrent),
      head(pinpoint::flight::kActions, tc.init_log_std),
      critic({critic_input_count(tc), 60, 17, 5, 1}, "critic"),
      aux(pinpoint::flight::kGruHidden, tc.aux_failure ? ppo::kAuxTargets : ppo::kAuxStateTargets,
          nn::Activation::kLinear, "aux"),
      critic_stats(critic_input_count(tc)),
      mode_(tc.mode),
      critic_inputs_(critic_input_count(tc)),
      has_aux_(tc.aux_coef > 0.0),
      frame_norm_(static_cast<std::uint32_t>(tc.frame_norm == "standardise" ? pinpoint::flight::FrameNorm::kStandardise
                                                                            : pinpoint::flight::FrameNorm::kNone)),
      altitude_norm_range_m_(tc.altitude_norm_range_m),
      altitude_norm_offset_m_(tc.altitude_norm_offset_m),
      terminal_altitude_range_m_(tc.terminal_altitude_range_m),
      terminal_altitude_offset_m_(tc.terminal_altitude_offset_m),
      seed_(seed),
      ppo_config_(tc.ppo) {
  ppo_config_.threads = tc.threads;
  Rng rng(derive_seed(seed, kInitStream));
  if (mode_ == Mode::kImage) {
    nn::init_policy(image_policy, rng);
  } else {
    init_state_policy(state_policy, rng);
  }
  nn::init_mlp(critic, rng, tc.critic_hidden_gain, 1.0);
  // Drawn after everything else, so that a run without the head initialises as before.
  if (has_aux_) nn::init_orthogonal(aux.W, 1.0, rng);
  const std::uint64_t shuffle_seed = derive_seed(seed, kShuffleStream);
  nn::Dense<float>* aux_head = has_aux_ ? &aux : nullptr;
  if (mode_ == Mode::kImage) {
    image_updater_ = std::make_unique<ppo::PpoUpdater>(image_policy, head, critic, ppo_config_, shuffle_seed, aux_head);
  } else {
    state_updater_ = std::make_unique<ppo::PpoUpdaterOf<StatePolicyNet<float>>>(state_policy, head, critic, ppo_config_,
                                                                                shuffle_seed, aux_head);
  }
}

ppo::UpdateDiagnostics Agent::update(ppo::RolloutStorage& rollout, std::int64_t update_index,
                                     const ppo::UpdateTerms& terms) {
  const Rng shuffle(derive_seed(derive_seed(seed_, kShuffleStream), static_cast<std::uint64_t>(update_index)));
  if (image_updater_) {
    image_updater_->rng() = shuffle;
    return image_updater_->update(rollout, terms);
  }
  state_updater_->rng() = shuffle;
  return state_updater_->update(rollout, terms);
}

const nn::ParamList<float>& Agent::params() const {
  return image_updater_ ? image_updater_->params() : state_updater_->params();
}
ppo::Adam& Agent::optimiser() { return image_updater_ ? image_updater_->optimiser() : state_updater_->optimiser(); }
double Agent::clip() const { return image_updater_ ? image_updater_->clip() : state_updater_->clip(); }
void Agent::set_clip(double c) {
  if (image_updater_) {
    image_updater_->set_clip(c);
  } else {
    state_updater_->set_clip(c);
  }
}

void Agent::set_lr(double lr) {
  if (image_updater_) {
    image_updater_->set_lr(lr);
  } else {
    state_updater_->set_lr(lr);
  }
}

void Agent::set_processes(Processes* processes) {
  if (image_updater_) {
    image_updater_->set_processes(processes);
  } else {
    state_updater_->set_processes(processes);
  }
}

void Agent::restore_adam_steps(std::int64_t steps) { optimiser().set_steps(steps); }

FrozenNormalisation Agent::frozen() const {
  FrozenNormalisation f;
  f.image.image_offset = static_cast<float>(image_stats.mean(0));
  f.image.image_scale = static_cast<float>(image_stats.scale(0));
  f.image.altitude_offset = static_cast<float>(vec_stats.mean(0));
  f.image.altitude_scale = static_cast<float>(vec_stats.scale(0));
  if (altitude_norm_range_m_ > 0.0) {
    f.image.altitude_offset = static_cast<float>(altitude_norm_offset_m_);
    f.image.altitude_scale = static_cast<float>(1.0 / altitude_norm_range_m_);
  }
  f.image.vz_offset = static_cast<float>(vec_stats.mean(1));
  f.image.vz_scale = static_cast<float>(vec_stats.scale(1));
  f.image.frame_norm = frame_norm_;
  if (terminal_altitude_range_m_ > 0.0) {
    f.image.terminal_offset = static_cast<float>(terminal_altitude_offset_m_);
    f.image.terminal_scale = static_cast<float>(1.0 / terminal_altitude_range_m_);
  }
  for (int i = 0; i < kStateInputs; ++i) {
    f.state_offset[i] = static_cast<float>(state_stats.mean(i));
    f.state_scale[i] = static_cast<float>(state_stats.scale(i));
  }
  f.critic_inputs = critic_inputs_;
  for (int i = 0; i < critic_inputs_; ++i) {
    f.critic_offset[i] = static_cast<float>(critic_stats.mean(i));
    f.critic_scale[i] = static_cast<float>(critic_stats.scale(i));
  }
  return f;
}

void Agent::update_statistics(const std::vector<float>& raw_pixels, const std::vector<float>& raw_vec,
                              const std::vector<float>& raw_state, const std::vector<float>& raw_critic) {
  if (mode_ == Mode::kImage) {
    image_stats.update_pooled(raw_pixels.data(), static_cast<long>(raw_pixels.size()));
    vec_stats.update(raw_vec.data(), static_cast<long>(raw_vec.size() / 2));
  } else {
    state_stats.update(raw_state.data(), static_cast<long>(raw_state.size() / kStateInputs));
  }
  critic_stats.update(raw_critic.data(), static_cast<long>(raw_critic.size() / critic_inputs_));
}

}  // namespace pinpoint::train

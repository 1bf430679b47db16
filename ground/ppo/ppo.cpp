#include "ground/ppo/ppo.hpp"

#include <algorithm>
#include <stdexcept>

namespace pinpoint::ppo {

std::string PpoConfig::validate() const {
  if (epochs < 1 || minibatches < 1 || window < 1) {
    return "epochs, minibatches and window must be >= 1";
  }
  if (!(lr > 0.0)) {
    return "lr must be > 0";
  }
  if (!(clip_init > 0.0 && clip_min > 0.0 && clip_min <= clip_max && clip_max < 1.0)) {
    return "need 0 < clip_min <= clip_max < 1 and clip_init > 0";
  }
  if (adaptive_clip && !(kl_target > 0.0 && clip_adapt_above > 1.0 && clip_adapt_factor > 1.0)) {
    return "adaptive clip needs kl_target > 0, clip_adapt_above > 1, clip_adapt_factor > 1";
  }
  if (kl_stop_factor > 0.0 && !(kl_target > 0.0)) {
    return "KL early stop needs kl_target > 0";
  }
  return returns.validate();
}

double adapt_clip(const PpoConfig& c, double clip, double kl) {
  if (!c.adaptive_clip) {
    return clip;
  }
  if (kl > c.clip_adapt_above * c.kl_target) {
    return std::max(clip / c.clip_adapt_factor, c.clip_min);
  }
  if (kl < c.kl_target / c.clip_adapt_above) {
    return std::min(clip * c.clip_adapt_factor, c.clip_max);
  }
  return clip;
}

PpoUpdater::PpoUpdater(nn::PolicyNet<float>& policy, DiagGaussian<float>& head,
                       nn::Mlp<float>& critic, const PpoConfig& config, std::uint64_t seed)
    : policy_(policy), head_(head), critic_(critic), c_(config), rng_(seed), clip_(config.clip_init) {
  const std::string err = c_.validate();
  if (!err.empty()) {
    throw std::invalid_argument("PpoConfig: " + err);
  }
  policy_.collect(params_);
  head_.collect(params_);
  critic_.collect(params_);
  adam_ = Adam(params_, c_.adam);
}

UpdateDiagnostics PpoUpdater::update(RolloutStorage& r) {
  UpdateDiagnostics d;
  d.clip = clip_;
  r.compute(c_.returns, c_.normalise_advantages);
  {  // explained variance of the rollout-time values
    double mr = 0.0, me = 0.0;
    const long n = r.steps();
    for (long t = 0; t < n; ++t) {
      mr += r.value_target(t);
      me += r.value_target(t) - r.value(t);
    }
    mr /= std::max(1L, n);
    me /= std::max(1L, n);
    double vr = 0.0, ve = 0.0;
    for (long t = 0; t < n; ++t) {
      vr += (r.value_target(t) - mr) * (r.value_target(t) - mr);
      const double e = r.value_target(t) - r.value(t) - me;
      ve += e * e;
    }
    d.explained_variance = vr > 0.0 ? 1.0 - ve / vr : 0.0;
  }
  const std::vector<Window> windows = make_windows(r, c_.window);
  LossCoefficients lc{clip_, c_.value_coef, c_.entropy_coef};
  double gn_sum = 0.0;
  for (int epoch = 0; epoch < c_.epochs && !d.early_stopped; ++epoch) {
    const auto mbs = make_minibatches(windows, c_.minibatches, rng_);
    if (batches_.size() < mbs.size()) {
      batches_.resize(mbs.size());
    }
    double pl = 0.0, vl = 0.0, ent = 0.0, kl = 0.0, cf = 0.0;
    int n = 0;
    for (std::size_t m = 0; m < mbs.size(); ++m) {
      WindowBatch<float>& b = batches_[m];
      fill_batch(r, mbs[m], c_.window, b);
      nn::zero_grads(params_);
      const LossStats st = ppo_loss(policy_, head_, critic_, b, lc, true, work_);
      pl += st.policy;
      vl += st.value;
      ent += st.entropy;
      kl += st.kl;
      cf += st.clip_fraction;
      ++n;
      if (c_.kl_stop_factor > 0.0 && st.kl > c_.kl_stop_factor * c_.kl_target) {
        d.early_stopped = true;  // this minibatch's step is not taken
        break;
      }
      gn_sum += clip_grad_norm(params_, c_.max_grad_norm);
      adam_.step(c_.lr);
      ++d.minibatch_steps;
    }
    d.epochs_run = epoch + 1;
    d.policy_loss = pl / n;
    d.value_loss = vl / n;
    d.entropy = ent / n;
    d.kl = kl / n;
    d.clip_fraction = cf / n;
  }
  d.grad_norm = d.minibatch_steps > 0 ? gn_sum / d.minibatch_steps : 0.0;
  clip_ = adapt_clip(c_, clip_, d.kl);
  d.next_clip = clip_;
  d.log_std_mean = static_cast<double>(head_.log_std.mean());
  return d;
}

}  // namespace pinpoint::ppo

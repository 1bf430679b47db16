// ground/train/recurrent_ppo.hpp - ppo::PpoUpdater and ppo::ppo_loss for any policy with
// nn::PolicyNet's calling convention (forward(image, vec, h0, keep, T, B) -> mean,
// backward(vec, dmean, dh0), collect(params)); the trainer uses it for the state-mode
// policy. ground/ppo types its updater on nn::PolicyNet, so this is a statement-for-
// statement copy of ppo.cpp's update() and ppo_loss.hpp (test_train_recurrent_ppo checks
// that, instantiated with nn::PolicyNet, it gives the same bits as ppo::PpoUpdater).
// When ground/ppo templates its updater on the policy type, this file can go.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ground/ppo/ppo.hpp"

namespace pinpoint::train {

template <class Policy>
ppo::LossStats ppo_loss_of(Policy& policy, ppo::DiagGaussian<float>& head, nn::Mlp<float>& critic,
                           const ppo::WindowBatch<float>& b, const ppo::LossCoefficients& c, bool backward,
                           ppo::PpoLossWork<float>& w) {
  using S = float;
  ppo::LossStats st;
  const nn::Mat<S>& mu = policy.forward(b.image, b.vec, b.h0, b.keep, b.T, b.B);
  head.log_prob(mu, b.action, w.logp);
  const nn::Mat<S>& v = critic.forward(b.critic);
  const Eigen::Index TB = mu.cols();
  const S n_valid = std::max(b.valid.sum(), S{1});
  const S lo = static_cast<S>(1.0 - c.clip);
  const S hi = static_cast<S>(1.0 + c.clip);
  w.glogp.resize(1, TB);
  w.dv.resize(1, TB);
  S pl = S{0}, vl = S{0}, kl = S{0}, clipped = S{0};
  for (Eigen::Index j = 0; j < TB; ++j) {
    const S m = b.valid(0, j);
    if (m == S{0}) {
      w.glogp(0, j) = S{0};
      w.dv(0, j) = S{0};
      continue;
    }
    const S lr = w.logp(0, j) - b.logp_old(0, j);
    const S ratio = std::exp(lr);
    const S A = b.adv(0, j);
    const S s1 = ratio * A;
    const S rc = std::min(std::max(ratio, lo), hi);
    const S s2 = rc * A;
    const bool unclipped_min = s1 <= s2;
    pl -= m * std::min(s1, s2);
    w.glogp(0, j) = unclipped_min ? -m * A * ratio / n_valid : S{0};
    const S e = v(0, j) - b.ret(0, j);
    vl += m * S{0.5} * e * e;
    w.dv(0, j) = static_cast<S>(c.value) * m * e / n_valid;
    kl += m * ((ratio - S{1}) - lr);
    clipped += (ratio < lo || ratio > hi) ? m : S{0};
  }
  st.policy = static_cast<double>(pl / n_valid);
  st.value = static_cast<double>(vl / n_valid);
  st.entropy = static_cast<double>(head.entropy());
  st.kl = static_cast<double>(kl / n_valid);
  st.clip_fraction = static_cast<double>(clipped / n_valid);
  st.valid_steps = static_cast<double>(n_valid);
  st.total = st.policy + c.value * st.value - c.entropy * st.entropy;
  if (backward) {
    head.backward_log_prob(mu, b.action, w.glogp, w.dmu);
    head.backward_entropy(static_cast<S>(-c.entropy));
    policy.backward(b.vec, w.dmu, nullptr);
    critic.backward(b.critic, w.dv, nullptr);
  }
  return st;
}

template <class Policy>
class PpoUpdaterOf {
 public:
  PpoUpdaterOf(Policy& policy, ppo::DiagGaussian<float>& head, nn::Mlp<float>& critic, const ppo::PpoConfig& config,
               std::uint64_t seed)
      : policy_(policy), head_(head), critic_(critic), c_(config), rng_(seed), clip_(config.clip_init) {
    const std::string err = c_.validate();
    if (!err.empty()) throw std::invalid_argument("PpoConfig: " + err);
    policy_.collect(params_);
    head_.collect(params_);
    critic_.collect(params_);
    adam_ = ppo::Adam(params_, c_.adam);
  }

  ppo::UpdateDiagnostics update(ppo::RolloutStorage& r) {
    ppo::UpdateDiagnostics d;
    d.clip = clip_;
    r.compute(c_.returns, c_.normalise_advantages);
    {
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
    const std::vector<ppo::Window> windows = ppo::make_windows(r, c_.window);
    ppo::LossCoefficients lc{clip_, c_.value_coef, c_.entropy_coef};
    double gn_sum = 0.0;
    for (int epoch = 0; epoch < c_.epochs && !d.early_stopped; ++epoch) {
      const auto mbs = ppo::make_minibatches(windows, c_.minibatches, rng_);
      if (batches_.size() < mbs.size()) batches_.resize(mbs.size());
      double pl = 0.0, vl = 0.0, ent = 0.0, kl = 0.0, cf = 0.0;
      int n = 0;
      for (std::size_t m = 0; m < mbs.size(); ++m) {
        ppo::WindowBatch<float>& b = batches_[m];
        ppo::fill_batch(r, mbs[m], c_.window, b);
        nn::zero_grads(params_);
        const ppo::LossStats st = ppo_loss_of(policy_, head_, critic_, b, lc, true, work_);
        pl += st.policy;
        vl += st.value;
        ent += st.entropy;
        kl += st.kl;
        cf += st.clip_fraction;
        ++n;
        if (c_.kl_stop_factor > 0.0 && st.kl > c_.kl_stop_factor * c_.kl_target) {
          d.early_stopped = true;
          break;
        }
        gn_sum += ppo::clip_grad_norm(params_, c_.max_grad_norm);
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
    clip_ = ppo::adapt_clip(c_, clip_, d.kl);
    d.next_clip = clip_;
    d.log_std_mean = static_cast<double>(head_.log_std.mean());
    return d;
  }

  double clip() const { return clip_; }
  void set_clip(double c) { clip_ = c; }
  const nn::ParamList<float>& params() const { return params_; }
  ppo::Adam& optimiser() { return adam_; }
  Rng& rng() { return rng_; }

 private:
  Policy& policy_;
  ppo::DiagGaussian<float>& head_;
  nn::Mlp<float>& critic_;
  ppo::PpoConfig c_;
  nn::ParamList<float> params_;
  ppo::Adam adam_;
  Rng rng_;
  double clip_;
  std::vector<ppo::WindowBatch<float>> batches_;
  ppo::PpoLossWork<float> work_;
};

}  // namespace pinpoint::train

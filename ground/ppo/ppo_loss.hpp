// ground/ppo/ppo_loss.hpp - the PPO objective over a batch of recurrent windows and its
// gradient through the critic, the Gaussian head and the 60-step GRU unroll.
//
//   ratio = exp(logp - logp_old)
//   L_pi = -mean_valid min(ratio A, clip(ratio, 1 - eps, 1 + eps) A)
//   L_v  = 1/2 mean_valid (V - R)^2
//   L    = L_pi + c_v L_v - c_H H
// Means are over the valid (unpadded) steps of the batch. Diagnostics: the approximate
// KL(old || new) = mean_valid ((ratio - 1) - log ratio) (non-negative, unbiased), the
// fraction of valid steps whose ratio lies outside [1 - eps, 1 + eps], the entropy.
#pragma once

#include <algorithm>
#include <cmath>

#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "ground/ppo/gaussian.hpp"

namespace pinpoint::ppo {

// One minibatch: B windows of T steps, time-major columns t * B + b (nn/tensor.hpp).
template <class S>
struct WindowBatch {
  int T = 0, B = 0;
  Mat<S> image;    // kPixels x TB (normalised)
  Mat<S> vec;      // 2 x TB (normalised)
  Mat<S> critic;   // critic inputs x TB (normalised)
  Mat<S> action;   // 3 x TB
  Mat<S> logp_old; // 1 x TB
  Mat<S> adv;      // 1 x TB
  Mat<S> ret;      // 1 x TB (value targets)
  Mat<S> valid;    // 1 x TB: 1 valid step, 0 padding
  Mat<S> h0;       // 73 x B: stored hidden state at each window start
  Mat<S> keep;     // T x B: 1 carry, 0 reset (see nn/gru.hpp)

  void resize(int T_, int B_, int critic_inputs) {
    T = T_;
    B = B_;
    const Eigen::Index TB = static_cast<Eigen::Index>(T) * B;
    image.resize(nn::PolicyNet<S>::kPixels, TB);
    vec.resize(2, TB);
    critic.resize(critic_inputs, TB);
    action.resize(3, TB);
    logp_old.resize(1, TB);
    adv.resize(1, TB);
    ret.resize(1, TB);
    valid.resize(1, TB);
    h0.resize(nn::PolicyNet<S>::kHidden, B);
    keep.resize(T, B);
  }
};

struct LossCoefficients {
  double clip = 0.2;      // eps (adapted by the updater)
  double value = 0.5;     // c_v
  double entropy = 0.0;   // c_H
};

struct LossStats {
  double total = 0.0, policy = 0.0, value = 0.0, entropy = 0.0;
  double kl = 0.0, clip_fraction = 0.0;
  double valid_steps = 0.0;
};

// Work buffers of the loss (sized once per batch shape).
template <class S>
struct PpoLossWork {
  Mat<S> logp, glogp, dmu, dv;
};

// Forward + (if backward) accumulate gradients of L into policy, head and critic.
// Policy: nn::PolicyNet<S>, or any network with its calling convention
// (forward(image, vec, h0, keep, T, B) -> mean, backward(vec, dmean, dh0)), such as the
// trainer's state-mode policy.
template <class Policy, class S>
LossStats ppo_loss(Policy& policy, DiagGaussian<S>& head, nn::Mlp<S>& critic,
                   const WindowBatch<S>& b, const LossCoefficients& c, bool backward,
                   PpoLossWork<S>& w) {
  LossStats st;
  const Mat<S>& mu = policy.forward(b.image, b.vec, b.h0, b.keep, b.T, b.B);
  head.log_prob(mu, b.action, w.logp);
  const Mat<S>& v = critic.forward(b.critic);
  const Eigen::Index TB = mu.cols();
  const S n_valid = std::max(b.valid.sum(), S{1});
  const S lo = static_cast<S>(1.0 - c.clip);
  const S hi = static_cast<S>(1.0 + c.clip);
  w.glogp.resize(1, TB);
  w.dv.resize(1, TB);
  S pl = S{0}, vl = S{0}, kl = S{0}, clipped = S{0};
  for (Eigen::Index j = 0; j < TB; ++j) {
    const S m = b.valid(0, j);
    if (m == S{0}) {  // padding: no contribution (its ratio may be anything)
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
    // d min(s1, s2) / d ratio: A where the unclipped term is the minimum, else 0.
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

}  // namespace pinpoint::ppo

// ground/ppo/ppo_loss.hpp - the PPO objective over a batch of recurrent windows and its
// gradient through the critic, the Gaussian head and the 60-step GRU unroll.
//
//   ratio = exp(logp - logp_old)
//   L_pi = -mean_valid min(ratio A, clip(ratio, 1 - eps, 1 + eps) A)
//   L_v  = 1/2 mean_valid (V - R)^2
//   L    = c_pg L_pi + c_v L_v - c_H H + c_im L_im + c_aux L_aux
// with the privileged-training terms (ground/train, the teacher-student schedule):
//   L_im  = mean_valid sum_i (mu_i - a*_i)^2       a* = the teacher's action (imitation)
//   L_aux = mean_valid sum_k (y_k - y*_k)^2        y = aux(h), a linear head on the GRU
//                                                  outputs; y* = the normalised true state
// c_pg = 0 turns the policy gradient off (pure imitation: the critic still learns).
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

// Auxiliary regression targets per step: the true r / kAuxPosScaleM and v / kAuxVelScaleMps
// (target frame), the scales fixed so that the head's error reads back in metres and m/s;
// then the engine failure: the failed axis one-hot (x, y, z) and its thrust shortfall
// (1 - factor) / kAuxFailureScale (0 without a failure). A head regresses the first
// kAuxStateTargets (r, v) or all kAuxTargets (with the failure: [train] aux_failure).
inline constexpr int kAuxStateTargets = 6;
inline constexpr int kAuxTargets = 10;
inline constexpr double kAuxPosScaleM = 1000.0;
inline constexpr double kAuxVelScaleMps = 50.0;
inline constexpr double kAuxFailureScale = 0.5;

// One minibatch: B windows of T steps, time-major columns t * B + b (nn/tensor.hpp).
template <class S>
struct WindowBatch {
  int T = 0, B = 0;
  Mat<S> image;       // kPixels x TB (normalised)
  Mat<S> vec;         // kVectorInputs x TB (normalised; flight/shapes.hpp)
  Mat<S> critic;      // critic inputs x TB (normalised)
  Mat<S> action;      // 3 x TB
  Mat<S> teacher;     // 3 x TB: the teacher's action (imitation target)
  Mat<S> aux_target;  // kAuxTargets x TB
  Mat<S> logp_old;    // 1 x TB
  Mat<S> adv;         // 1 x TB
  Mat<S> ret;         // 1 x TB (value targets)
  Mat<S> valid;       // 1 x TB: 1 valid step, 0 padding
  Mat<S> h0;          // 73 x B: stored hidden state at each window start
  Mat<S> keep;        // T x B: 1 carry, 0 reset (see nn/gru.hpp)

  void resize(int T_, int B_, int critic_inputs) {
    T = T_;
    B = B_;
    const Eigen::Index TB = static_cast<Eigen::Index>(T) * B;
    image.resize(nn::PolicyNet<S>::kPixels, TB);
    vec.resize(pinpoint::flight::kVectorInputs, TB);
    critic.resize(critic_inputs, TB);
    action.resize(3, TB);
    teacher.resize(3, TB);
    aux_target.resize(kAuxTargets, TB);
    logp_old.resize(1, TB);
    adv.resize(1, TB);
    ret.resize(1, TB);
    valid.resize(1, TB);
    h0.resize(nn::PolicyNet<S>::kHidden, B);
    keep.resize(T, B);
  }
};

struct LossCoefficients {
  double clip = 0.2;             // eps (adapted by the updater)
  double value = 0.5;            // c_v
  double entropy = 0.0;          // c_H
  double policy_gradient = 1.0;  // c_pg
  double imitation = 0.0;        // c_im
  double aux = 0.0;              // c_aux (needs an aux head)
  // The divisor of the means (0: this batch's valid steps). A shard of a larger batch
  // passes the whole batch's count, so that the shards' losses and gradients add up to
  // the batch's (ppo.hpp, shards).
  double n_valid = 0.0;
};

struct LossStats {
  double total = 0.0, policy = 0.0, value = 0.0, entropy = 0.0;
  double kl = 0.0, clip_fraction = 0.0;
  double imitation = 0.0, aux = 0.0;  // L_im, L_aux (computed whenever the inputs exist)
  double valid_steps = 0.0;
};

// Adds b's terms to a: the sum over a minibatch's shards (each term is already divided by
// the whole minibatch's valid steps) and over an epoch's minibatches (then averaged). The
// entropy only with_entropy: in a sharded minibatch shard 0 carries the whole batch's.
inline void add_loss_terms(LossStats& a, const LossStats& b, bool with_entropy) {
  a.policy += b.policy;
  a.value += b.value;
  if (with_entropy) a.entropy += b.entropy;
  a.kl += b.kl;
  a.clip_fraction += b.clip_fraction;
  a.imitation += b.imitation;
  a.aux += b.aux;
}

// L from its terms (also the sum over the shards of a minibatch, ppo.hpp).
inline double total_loss(const LossCoefficients& c, const LossStats& st) {
  return c.policy_gradient * st.policy + c.value * st.value - c.entropy * st.entropy + c.imitation * st.imitation +
         c.aux * st.aux;
}

// Work buffers of the loss (sized once per batch shape).
template <class S>
struct PpoLossWork {
  Mat<S> logp, glogp, dmu, dv, dim, aux_y, daux, dh_aux;
};

// The clipped surrogate's, the value's and the KL's sums over the valid samples, and the
// gradients of L with respect to the log-probabilities (w.glogp) and values (w.dv).
template <class S>
struct SurrogateSums {
  S pl = S{0}, vl = S{0}, kl = S{0}, clipped = S{0};
};

template <class S>
SurrogateSums<S> surrogate_terms(const Mat<S>& v, const WindowBatch<S>& b, const LossCoefficients& c, S n_valid,
                                 Eigen::Index TB, PpoLossWork<S>& w) {
  const S lo = static_cast<S>(1.0 - c.clip);
  const S hi = static_cast<S>(1.0 + c.clip);
  w.glogp.resize(1, TB);
  w.dv.resize(1, TB);
  SurrogateSums<S> t;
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
    t.pl -= m * std::min(s1, s2);
    w.glogp(0, j) = unclipped_min ? -static_cast<S>(c.policy_gradient) * m * A * ratio / n_valid : S{0};
    const S e = v(0, j) - b.ret(0, j);
    t.vl += m * S{0.5} * e * e;
    w.dv(0, j) = static_cast<S>(c.value) * m * e / n_valid;
    t.kl += m * ((ratio - S{1}) - lr);
    t.clipped += (ratio < lo || ratio > hi) ? m : S{0};
  }
  return t;
}

// Forward + (if backward) accumulate gradients of L into policy, head, critic and the
// auxiliary head (`aux`, may be null: then L_aux is not computed).
// Policy: nn::PolicyNet<S>, or any network with its calling convention
// (forward(image, vec, h0, keep, T, B) -> mean, hidden() -> GRU outputs,
// backward(vec, dmean, dh0, dh_extra)), such as the trainer's state-mode policy.
template <class Policy, class S>
LossStats ppo_loss(Policy& policy, DiagGaussian<S>& head, nn::Mlp<S>& critic, nn::Dense<S>* aux,
                   const WindowBatch<S>& b, const LossCoefficients& c, bool backward, PpoLossWork<S>& w) {
  LossStats st;
  const Mat<S>& mu = policy.forward(b.image, b.vec, b.h0, b.keep, b.T, b.B);
  head.log_prob(mu, b.action, w.logp);
  const Mat<S>& v = critic.forward(b.critic);
  const Eigen::Index TB = mu.cols();
  const S n_valid = c.n_valid > 0.0 ? static_cast<S>(c.n_valid) : std::max(b.valid.sum(), S{1});
  const SurrogateSums<S> sums = surrogate_terms(v, b, c, n_valid, TB, w);
  st.policy = static_cast<double>(sums.pl / n_valid);
  st.value = static_cast<double>(sums.vl / n_valid);
  st.entropy = static_cast<double>(head.entropy());
  st.kl = static_cast<double>(sums.kl / n_valid);
  st.clip_fraction = static_cast<double>(sums.clipped / n_valid);
  st.valid_steps = static_cast<double>(n_valid);
  // Imitation: squared distance of the mean to the teacher's action.
  w.dim.resize(mu.rows(), TB);
  w.dim.array() = (mu - b.teacher).array().rowwise() * b.valid.row(0).array();
  st.imitation = static_cast<double>((w.dim.array() * (mu - b.teacher).array()).sum() / n_valid);
  // Auxiliary state head on the GRU outputs.
  if (aux != nullptr) {
    const Mat<S>& h = policy.hidden();
    w.aux_y.resize(aux->out(), TB);
    aux->forward(h, w.aux_y);
    w.daux.resize(aux->out(), TB);
    const auto target = b.aux_target.topRows(aux->out());
    w.daux.array() = (w.aux_y - target).array().rowwise() * b.valid.row(0).array();
    st.aux = static_cast<double>((w.daux.array() * (w.aux_y - target).array()).sum() / n_valid);
  }
  st.total = total_loss(c, st);
  if (backward) {
    head.backward_log_prob(mu, b.action, w.glogp, w.dmu);
    head.backward_entropy(static_cast<S>(-c.entropy));
    if (c.imitation != 0.0) w.dmu += (S{2} * static_cast<S>(c.imitation) / n_valid) * w.dim;
    const Mat<S>* dh_extra = nullptr;
    if (aux != nullptr && c.aux != 0.0) {
      w.daux *= S{2} * static_cast<S>(c.aux) / n_valid;
      aux->backward(policy.hidden(), w.aux_y, w.daux, &w.dh_aux);
      dh_extra = &w.dh_aux;
    }
    policy.backward(b.vec, w.dmu, nullptr, dh_extra);
    critic.backward(b.critic, w.dv, nullptr);
  }
  return st;
}

}  // namespace pinpoint::ppo

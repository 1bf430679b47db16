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
// Privileged training (UpdateTerms): the imitation and auxiliary-head terms of
// ppo_loss.hpp join the loss with per-update weights; with policy_gradient = 0 (pure
// imitation) neither the KL early stop nor the clip adaptation applies, since the
// rollout's actions were not all drawn from the policy.
//
// Shards: every minibatch is split into `shards` contiguous groups of windows whose
// losses are computed on replicas of the networks (on up to `threads` threads) and whose
// gradients are added in shard order, then one Adam step. Each shard divides by the
// whole minibatch's valid-step count, so the sum is the minibatch's gradient; the result
// depends on `shards` (float addition order), never on `threads`. With processes
// (set_processes, shard_exchange.hpp) each process computes its share of the shards and
// they are exchanged before the same sum: the result depends on `shards` only.
#pragma once

#include <thread>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "ground/ppo/adam.hpp"
#include "ground/ppo/gaussian.hpp"
#include "ground/ppo/ppo_loss.hpp"
#include "ground/ppo/returns.hpp"
#include "ground/ppo/rollout.hpp"
#include "ground/ppo/shard_exchange.hpp"
#include "common/rng.hpp"

namespace pinpoint::ppo {

struct PpoConfig {
  int epochs = 4;
  int minibatches = 4;
  int window = 60;  // GRU unroll (spec: 60)
  double lr = 3e-4;
  AdamConfig adam{};
  double max_grad_norm = 0.5;  // <= 0: no clipping
  double clip_init = 0.2;
  bool adaptive_clip = true;
  double kl_target = 0.008;  // spec section 6
  double clip_min = 0.02;
  double clip_max = 0.3;
  double clip_adapt_above = 2.0;
  double clip_adapt_factor = 1.5;
  double kl_stop_factor = 4.0;  // <= 0: never stop early
  double value_coef = 0.5;
  double entropy_coef = 0.0;
  int shards = 1;   // pieces of each minibatch (see above)
  int threads = 1;  // threads computing the shards
  bool normalise_advantages = true;
  ReturnsConfig returns{};
  std::string validate() const;  // empty if valid
};

// Named diagnostics of one update (written as they are to train.csv).
struct UpdateDiagnostics {
  double policy_loss = 0.0;  // means over the minibatches of the last epoch run
  double value_loss = 0.0;
  double entropy = 0.0;
  double kl = 0.0;
  double clip_fraction = 0.0;
  double clip = 0.0;                // clip parameter used in this update
  double next_clip = 0.0;           // after adaptation
  double grad_norm = 0.0;           // mean pre-clipping gradient norm
  double explained_variance = 0.0;  // 1 - Var(R - V_old) / Var(R) over the rollout
  int epochs_run = 0;
  int minibatch_steps = 0;
  bool early_stopped = false;
  double log_std_mean = 0.0;
  double imitation_loss = 0.0;  // L_im, L_aux (means over the minibatches of the last epoch)
  double aux_loss = 0.0;
};

// Per-update weights of the loss terms (ppo_loss.hpp LossCoefficients).
struct UpdateTerms {
  double policy_gradient = 1.0;
  double imitation = 0.0;
  double aux = 0.0;
};

// The rule above, as a pure function.
double adapt_clip(const PpoConfig& c, double clip, double kl);

// Policy: nn::PolicyNet<float> (PpoUpdater below) or any network with its calling
// convention and collect(params) (the trainer's state-mode policy).
template <class Policy>
class PpoUpdaterOf {
 public:
  // aux (may be null): the auxiliary state head, trained with the same optimiser.
  PpoUpdaterOf(Policy& policy, DiagGaussian<float>& head, nn::Mlp<float>& critic, const PpoConfig& config,
               std::uint64_t seed, nn::Dense<float>* aux = nullptr)
      : policy_(policy), head_(head), critic_(critic), aux_(aux), c_(config), rng_(seed), clip_(config.clip_init) {
    const std::string err = c_.validate();
    if (!err.empty()) {
      throw std::invalid_argument("PpoConfig: " + err);
    }
    policy_.collect(params_);
    head_.collect(params_);
    critic_.collect(params_);
    if (aux_ != nullptr) aux_->collect(params_);
    adam_ = Adam(params_, c_.adam);
    for (int k = 1; k < c_.shards; ++k) {
      replicas_.push_back(std::make_unique<Replica>(policy_, head_, critic_, aux_));
    }
  }

  // Computes advantages/targets on `rollout` (modifies it) and runs the epochs.
  UpdateDiagnostics update(RolloutStorage& r, const UpdateTerms& terms = {}) {
    if (terms.aux != 0.0 && aux_ == nullptr) {
      throw std::invalid_argument("PpoUpdater: an auxiliary loss weight without an auxiliary head");
    }
    const bool pg = terms.policy_gradient != 0.0;
    UpdateDiagnostics d;
    d.clip = clip_;
    r.compute(c_.returns, c_.normalise_advantages);
    d.explained_variance = explained_variance(r);
    const std::vector<Window> windows = make_windows(r, c_.window);
    LossCoefficients lc{clip_, c_.value_coef, c_.entropy_coef, terms.policy_gradient, terms.imitation, terms.aux};
    double gn_sum = 0.0;
    for (int epoch = 0; epoch < c_.epochs && !d.early_stopped; ++epoch) {
      run_epoch(r, windows, lc, pg, d, gn_sum);
      d.epochs_run = epoch + 1;
    }
    d.grad_norm = d.minibatch_steps > 0 ? gn_sum / d.minibatch_steps : 0.0;
    if (pg) clip_ = adapt_clip(c_, clip_, d.kl);
    d.next_clip = clip_;
    d.log_std_mean = static_cast<double>(head_.log_std.mean());
    return d;
  }
  double clip() const { return clip_; }
  void set_clip(double c) { clip_ = c; }
  double lr() const { return c_.lr; }
  void set_lr(double lr) { c_.lr = lr; }
  const nn::ParamList<float>& params() const { return params_; }
  Adam& optimiser() { return adam_; }
  Rng& rng() { return rng_; }
  // Data parallel over processes (null: this one alone); needs shards >= processes.
  void set_processes(Processes* p) {
    if (p != nullptr && p->size() > c_.shards) throw std::invalid_argument("PpoUpdater: fewer shards than processes");
    procs_ = p;
  }

 private:
  // A copy of the networks for one shard, with its own gradients and buffers.
  struct Replica {
    Policy policy;
    DiagGaussian<float> head;
    nn::Mlp<float> critic;
    nn::Dense<float> aux;
    nn::ParamList<float> params;
    WindowBatch<float> batch;
    PpoLossWork<float> work;
    LossStats st;
    Replica(const Policy& p, const DiagGaussian<float>& h, const nn::Mlp<float>& c, const nn::Dense<float>* a)
        : policy(p), head(h), critic(c) {
      policy.collect(params);
      head.collect(params);
      critic.collect(params);
      if (a != nullptr) {
        aux = *a;
        aux.collect(params);
      }
    }
  };

  // The fraction of the return targets' variance the rollout-time values explain.
  static double explained_variance(const RolloutStorage& r) {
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
    return vr > 0.0 ? 1.0 - ve / vr : 0.0;
  }

  // One epoch: a step per minibatch (stopped early, without its step, when the policy
  // moved too far); its mean loss terms into d, the steps' gradient norms into gn_sum.
  void run_epoch(const RolloutStorage& r, const std::vector<Window>& windows, const LossCoefficients& lc, bool pg,
                 UpdateDiagnostics& d, double& gn_sum) {
    const auto mbs = make_minibatches(windows, c_.minibatches, rng_);
    if (batches_.size() < mbs.size()) batches_.resize(mbs.size());
    LossStats sum;
    int n = 0;
    for (std::size_t m = 0; m < mbs.size(); ++m) {
      WindowBatch<float>& b = batches_[m];
      nn::zero_grads(params_);
      LossStats st;
      if (replicas_.empty()) {
        fill_batch(r, mbs[m], c_.window, b);
        st = ppo_loss(policy_, head_, critic_, aux_, b, lc, true, work_);
      } else {
        st = sharded_loss(r, mbs[m], lc, b);
      }
      add_loss_terms(sum, st, true);
      ++n;
      if (pg && c_.kl_stop_factor > 0.0 && st.kl > c_.kl_stop_factor * c_.kl_target) {
        d.early_stopped = true;  // this minibatch's step is not taken
        break;
      }
      gn_sum += clip_grad_norm(params_, c_.max_grad_norm);
      adam_.step(c_.lr);
      ++d.minibatch_steps;
    }
    d.policy_loss = sum.policy / n;
    d.value_loss = sum.value / n;
    d.entropy = sum.entropy / n;
    d.kl = sum.kl / n;
    d.clip_fraction = sum.clip_fraction / n;
    d.imitation_loss = sum.imitation / n;
    d.aux_loss = sum.aux / n;
  }

  // The loss and gradient (into params_) of one minibatch, split over the replicas.
  LossStats sharded_loss(const RolloutStorage& r, const std::vector<Window>& mb, const LossCoefficients& lc,
                         WindowBatch<float>& b0) {
    const std::size_t S = replicas_.size() + 1;
    double n_total = 0.0;
    for (const Window& w : mb) n_total += w.length;
    LossCoefficients c = lc;
    c.n_valid = std::max(1.0, n_total);
    auto piece = [&](std::size_t k) {
      const std::size_t lo = mb.size() * k / S, hi = mb.size() * (k + 1) / S;
      return std::vector<Window>(mb.begin() + static_cast<long>(lo), mb.begin() + static_cast<long>(hi));
    };
    LossStats st0;
    auto run = [&](std::size_t k) {
      if (!owns_shard(procs_, k, S)) return;
      if (k == 0) {
        fill_batch(r, piece(0), c_.window, b0);
        st0 = ppo_loss(policy_, head_, critic_, aux_, b0, c, true, work_);
        return;
      }
      Replica& rep = *replicas_[k - 1];
      for (std::size_t i = 0; i < params_.size(); ++i) {  // current parameters, zero gradients
        std::copy(params_[i].value, params_[i].value + params_[i].size, rep.params[i].value);
      }
      nn::zero_grads(rep.params);
      LossCoefficients ck = c;
      ck.entropy = 0.0;  // the entropy term belongs to the whole batch: shard 0 has it
      fill_batch(r, piece(k), c_.window, rep.batch);
      rep.st = ppo_loss(rep.policy, rep.head, rep.critic, aux_ != nullptr ? &rep.aux : nullptr, rep.batch, ck, true,
                        rep.work);
    };
    const std::size_t T = static_cast<std::size_t>(std::max(1, std::min<int>(c_.threads, static_cast<int>(S))));
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < T; ++t) {
      pool.emplace_back([&, t] {
        for (std::size_t k = t; k < S; k += T) run(k);
      });
    }
    for (std::size_t k = 0; k < S; k += T) run(k);
    for (auto& th : pool) th.join();
    if (procs_ != nullptr && procs_->size() > 1) {  // every shard's gradient from its process
      std::vector<ShardSlot> slots{{&params_, &st0}};
      for (auto& rep : replicas_) slots.push_back({&rep->params, &rep->st});
      exchange_shards(*procs_, slots);
    }
    LossStats st = st0;
    for (const auto& rep : replicas_) {
      for (std::size_t i = 0; i < params_.size(); ++i) {
        float* g = params_[i].grad;
        const float* gr = rep->params[i].grad;
        for (Eigen::Index j = 0; j < params_[i].size; ++j) g[j] += gr[j];
      }
      add_loss_terms(st, rep->st, false);
    }
    st.valid_steps = n_total;
    st.total = total_loss(c, st);
    return st;
  }

  Policy& policy_;
  DiagGaussian<float>& head_;
  nn::Mlp<float>& critic_;
  nn::Dense<float>* aux_;
  PpoConfig c_;
  nn::ParamList<float> params_;
  Adam adam_;
  Rng rng_;
  double clip_;
  std::vector<WindowBatch<float>> batches_;
  PpoLossWork<float> work_;
  std::vector<std::unique_ptr<Replica>> replicas_;
  Processes* procs_ = nullptr;
};

using PpoUpdater = PpoUpdaterOf<nn::PolicyNet<float>>;

}  // namespace pinpoint::ppo

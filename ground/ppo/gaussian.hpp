// ground/ppo/gaussian.hpp - diagonal Gaussian policy head with a learned,
// state-independent log standard deviation (spec section 6: the mean is the network
// output; deployed deterministic = the mean).
//   log p(a) = -1/2 sum_i ((a_i - mu_i) / sigma_i)^2 - sum_i log sigma_i - d/2 log(2 pi)
//   H = sum_i log sigma_i + d/2 (1 + log(2 pi))
#pragma once

#include <cmath>
#include <string>

#include "ground/nn/tensor.hpp"
#include "common/rng.hpp"

namespace pinpoint::ppo {

using nn::CRef;
using nn::Mat;
using nn::Vec;

template <class S>
struct DiagGaussian {
  Vec<S> log_std, dlog_std;
  std::string name = "log_std";

  DiagGaussian() = default;
  DiagGaussian(int dims, double init_log_std)
      : log_std(Vec<S>::Constant(dims, static_cast<S>(init_log_std))), dlog_std(Vec<S>::Zero(dims)) {}

  int dims() const { return static_cast<int>(log_std.size()); }

  void collect(nn::ParamList<S>& ps) { ps.push_back({name.c_str(), log_std.data(), dlog_std.data(), log_std.size()}); }

  static S log_2pi() { return static_cast<S>(1.8378770664093454835606594728112); }

  // logp (1 x N) of actions a (d x N) under means mu (d x N).
  void log_prob(const CRef<S>& mu, const CRef<S>& a, Mat<S>& logp) const {
    logp.resize(1, mu.cols());
    const S base = -log_std.sum() - S{0.5} * static_cast<S>(dims()) * log_2pi();
    for (Eigen::Index n = 0; n < mu.cols(); ++n) {
      S q = S{0};
      for (int i = 0; i < dims(); ++i) {
        const S u = (a(i, n) - mu(i, n)) * std::exp(-log_std[i]);
        q += u * u;
      }
      logp(0, n) = base - S{0.5} * q;
    }
  }

  S entropy() const { return log_std.sum() + S{0.5} * static_cast<S>(dims()) * (S{1} + log_2pi()); }

  // Given g = dL/dlogp (1 x N): writes dL/dmu (d x N) and accumulates dL/dlog_std.
  void backward_log_prob(const CRef<S>& mu, const CRef<S>& a, const CRef<S>& g, Mat<S>& dmu) {
    dmu.resize(mu.rows(), mu.cols());
    for (Eigen::Index n = 0; n < mu.cols(); ++n) {
      for (int i = 0; i < dims(); ++i) {
        const S inv_var = std::exp(S{-2} * log_std[i]);
        const S d = a(i, n) - mu(i, n);
        dmu(i, n) = g(0, n) * d * inv_var;
        dlog_std[i] += g(0, n) * (d * d * inv_var - S{1});
      }
    }
  }

  // dL/dH = g: accumulates into dlog_std (dH/dlog_std_i = 1).
  void backward_entropy(S g) { dlog_std.array() += g; }

  // a = mu + sigma * eps, eps ~ N(0, I) from the project generator.
  void sample(const CRef<S>& mu, Rng& rng, Mat<S>& a) const {
    a.resize(mu.rows(), mu.cols());
    for (Eigen::Index n = 0; n < mu.cols(); ++n) {
      for (int i = 0; i < dims(); ++i) {
        a(i, n) = mu(i, n) + std::exp(log_std[i]) * static_cast<S>(rng.normal());
      }
    }
  }
};

}  // namespace pinpoint::ppo

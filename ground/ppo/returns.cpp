#include "ground/ppo/returns.hpp"

#include <cmath>

#include "ground/ppo/normaliser.hpp"

namespace pinpoint::ppo {

std::string ReturnsConfig::validate() const {
  if (!(gamma > 0.0 && gamma <= 1.0)) {
    return "gamma must be in (0, 1]";
  }
  if (gamma_terminal >= 0.0 && !(gamma_terminal > 0.0 && gamma_terminal <= 1.0)) {
    return "gamma_terminal must be in (0, 1] (or negative: same as gamma)";
  }
  if (gae && !(lambda >= 0.0 && lambda <= 1.0)) {
    return "lambda must be in [0, 1]";
  }
  if (gae && gamma_terminal >= 0.0) {
    return "GAE uses one discount: gamma_terminal needs gae = false";
  }
  return {};
}

void compute_returns(const ReturnsConfig& c, const EpisodeRewards& e, float* adv, float* ret) {
  const int T = e.T;
  if (T <= 0) {
    return;
  }
  const double boot = e.terminated ? 0.0 : static_cast<double>(e.value_boot);
  if (!c.gae) {
    const double gt = c.gamma_terminal >= 0.0 ? c.gamma_terminal : c.gamma;
    double g_shape = boot;  // return of the shaping stream (bootstrapped if truncated)
    double g_term = 0.0;    // return of the terminal stream
    for (int t = T - 1; t >= 0; --t) {
      g_shape = static_cast<double>(e.shaping[t]) + c.gamma * g_shape;
      g_term = static_cast<double>(e.terminal[t]) + gt * g_term;
      const double R = g_shape + g_term;
      ret[t] = static_cast<float>(R);
      adv[t] = static_cast<float>(R - static_cast<double>(e.value[t]));
    }
    return;
  }
  double a = 0.0;
  for (int t = T - 1; t >= 0; --t) {
    const double v_next = t + 1 < T ? static_cast<double>(e.value[t + 1]) : boot;
    const double r = static_cast<double>(e.shaping[t]) + static_cast<double>(e.terminal[t]);
    const double delta = r + c.gamma * v_next - static_cast<double>(e.value[t]);
    a = delta + c.gamma * c.lambda * a;
    adv[t] = static_cast<float>(a);
    ret[t] = static_cast<float>(a + static_cast<double>(e.value[t]));
  }
}

void normalise_advantages(float* a, long n) {
  if (n <= 0) {
    return;
  }
  const MeanM2 s = mean_m2(a, n);
  const double sd = std::sqrt(s.m2 / static_cast<double>(n));
  for (long i = 0; i < n; ++i) {
    a[i] = static_cast<float>((a[i] - s.mean) / (sd + 1e-8));
  }
}

}  // namespace pinpoint::ppo

// ground/ppo/returns.hpp - value targets and advantages of one episode.
//
// Rewards come in two streams (spec section 7): the per-step shaping terms and the
// terminal bonus (kappa [...]) paid at the last step. Value targets:
//   discounted (default): R_t = sum_k gamma^k r_shape(t+k) + gamma_T^(T-1-t) r_term(T-1)
//     (gamma_T = gamma_terminal if set (>= 0), else gamma: separate discounts for the
//     shaping and the terminal reward), plus gamma^(T-t) V_boot for a truncated episode;
//     advantage A_t = R_t - V_t.
//   GAE(lambda): delta_t = r_t + gamma V_{t+1} - V_t (V_T = 0 if terminated, V_boot if
//     truncated), A_t = sum_k (gamma lambda)^k delta_{t+k}, R_t = A_t + V_t. GAE has one
//     discount, so it rejects gamma_terminal (validate()).
#pragma once

#include <string>
#include <vector>

namespace pinpoint::ppo {

struct ReturnsConfig {
  double gamma = 0.99;
  double gamma_terminal = -1.0;  // < 0: same as gamma
  bool gae = false;
  double lambda = 0.95;
  // Empty if valid, else the reason.
  std::string validate() const;
};

struct EpisodeRewards {
  const float* shaping = nullptr;   // [T]
  const float* terminal = nullptr;  // [T] (normally zero but at T - 1)
  const float* value = nullptr;     // [T] critic values V(s_t) at rollout time
  int T = 0;
  bool terminated = true;  // false: cut by a step limit, bootstrapped from value_boot
  float value_boot = 0.0f;
};

// Writes advantages and value targets ([T] each).
void compute_returns(const ReturnsConfig& c, const EpisodeRewards& e, float* advantages, float* returns);

// In place over n values: (x - mean) / (std + 1e-8) (population std).
void normalise_advantages(float* a, long n);

}  // namespace pinpoint::ppo

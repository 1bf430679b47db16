// ground/ppo/adam.hpp - Adam (Kingma & Ba, bias-corrected) over a parameter list, and
// gradient-norm clipping (the global L2 norm over every tensor of the list).
#pragma once

#include <cstdint>

#include "ground/nn/tensor.hpp"

namespace pinpoint::ppo {

struct AdamConfig {
  double lr = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

class Adam {
 public:
  Adam() = default;
  Adam(const nn::ParamList<float>& params, const AdamConfig& c);
  // One step with the gradients currently in the list, at learning rate lr.
  void step(double lr);
  std::int64_t steps() const { return t_; }
  // Resume: the step count of a checkpoint (the bias corrections depend on it).
  void set_steps(std::int64_t t) { t_ = t; }
  const AdamConfig& config() const { return c_; }
  // Moments, flat in list order (for checkpoints).
  nn::Vec<double>& m() { return m_; }
  nn::Vec<double>& v() { return v_; }

 private:
  nn::ParamList<float> ps_;
  AdamConfig c_;
  nn::Vec<double> m_, v_;
  std::int64_t t_ = 0;
};

// Global L2 norm of the gradients.
double grad_norm(const nn::ParamList<float>& ps);
// If the norm exceeds max_norm (> 0), scales every gradient by max_norm / norm.
// Returns the norm before clipping.
double clip_grad_norm(const nn::ParamList<float>& ps, double max_norm);

}  // namespace pinpoint::ppo

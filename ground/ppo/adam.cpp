#include "ground/ppo/adam.hpp"

#include <cmath>

namespace pinpoint::ppo {

Adam::Adam(const nn::ParamList<float>& params, const AdamConfig& c) : ps_(params), c_(c) {
  const Eigen::Index n = nn::param_count(ps_);
  m_ = nn::Vec<double>::Zero(n);
  v_ = nn::Vec<double>::Zero(n);
}

void Adam::step(double lr) {
  ++t_;
  const double bc1 = 1.0 - std::pow(c_.beta1, static_cast<double>(t_));
  const double bc2 = 1.0 - std::pow(c_.beta2, static_cast<double>(t_));
  Eigen::Index k = 0;
  for (const auto& p : ps_) {
    for (Eigen::Index i = 0; i < p.size; ++i, ++k) {
      const double g = p.grad[i];
      m_[k] = c_.beta1 * m_[k] + (1.0 - c_.beta1) * g;
      v_[k] = c_.beta2 * v_[k] + (1.0 - c_.beta2) * g * g;
      const double mh = m_[k] / bc1;
      const double vh = v_[k] / bc2;
      p.value[i] = static_cast<float>(p.value[i] - lr * mh / (std::sqrt(vh) + c_.eps));
    }
  }
}

double grad_norm(const nn::ParamList<float>& ps) {
  double s = 0.0;
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      s += static_cast<double>(p.grad[i]) * p.grad[i];
    }
  }
  return std::sqrt(s);
}

double clip_grad_norm(const nn::ParamList<float>& ps, double max_norm) {
  const double n = grad_norm(ps);
  if (max_norm > 0.0 && n > max_norm) {
    const float s = static_cast<float>(max_norm / n);
    for (const auto& p : ps) {
      for (Eigen::Index i = 0; i < p.size; ++i) {
        p.grad[i] *= s;
      }
    }
  }
  return n;
}

}  // namespace pinpoint::ppo

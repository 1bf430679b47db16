#include "ground/ppo/normaliser.hpp"

#include <cmath>
#include <stdexcept>

namespace pinpoint::ppo {

void RunningMeanVar::merge(int i, double n_b, double mean_b, double m2_b) {
  const double n_a = count_;
  const double n = n_a + n_b;
  const double d = mean_b - mean_[i];
  mean_[i] += d * n_b / n;
  m2_[i] += m2_b + d * d * n_a * n_b / n;
}

void RunningMeanVar::update(const float* x, long n) {
  if (n <= 0) {
    return;
  }
  const int D = dims();
  for (int i = 0; i < D; ++i) {
    double mean = 0.0;
    for (long k = 0; k < n; ++k) {
      mean += x[k * D + i];
    }
    mean /= static_cast<double>(n);
    double m2 = 0.0;
    for (long k = 0; k < n; ++k) {
      const double d = x[k * D + i] - mean;
      m2 += d * d;
    }
    merge(i, static_cast<double>(n), mean, m2);
  }
  count_ += static_cast<double>(n);
}

MeanM2 mean_m2(const float* x, long n) {
  double mean = 0.0;
  for (long k = 0; k < n; ++k) {
    mean += x[k];
  }
  mean /= static_cast<double>(n);
  double m2 = 0.0;
  for (long k = 0; k < n; ++k) {
    const double d = x[k] - mean;
    m2 += d * d;
  }
  return {mean, m2};
}

void RunningMeanVar::update_pooled(const float* x, long n) {
  if (n <= 0) {
    return;
  }
  const MeanM2 s = mean_m2(x, n);
  merge(0, static_cast<double>(n), s.mean, s.m2);
  count_ += static_cast<double>(n);
}

double RunningMeanVar::scale(int i, double eps) const { return count_ > 0.0 ? 1.0 / std::sqrt(var(i) + eps) : 1.0; }

void RunningMeanVar::restore(double count, const std::vector<double>& mean, const std::vector<double>& m2) {
  if (mean.size() != mean_.size() || m2.size() != m2_.size() || !(count >= 0.0)) {
    throw std::invalid_argument("RunningMeanVar::restore: state of another shape");
  }
  count_ = count;
  mean_ = mean;
  m2_ = m2;
}

void ObservationNormaliser::update(const float* pixels, long n_frames, int pixels_per_frame, const float* alt_vz) {
  image.update_pooled(pixels, n_frames * pixels_per_frame);
  vector.update(alt_vz, n_frames);
}

pinpoint::flight::Normalisation ObservationNormaliser::frozen() const {
  pinpoint::flight::Normalisation n{};
  n.image_offset = static_cast<float>(image.mean(0));
  n.image_scale = static_cast<float>(image.scale(0));
  n.altitude_offset = static_cast<float>(vector.mean(0));
  n.altitude_scale = static_cast<float>(vector.scale(0));
  n.vz_offset = static_cast<float>(vector.mean(1));
  n.vz_scale = static_cast<float>(vector.scale(1));
  return n;
}

}  // namespace pinpoint::ppo

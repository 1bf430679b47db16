// ground/ppo/normaliser.hpp - running mean / variance of observations (Chan et al.'s
// parallel merge, in double), frozen into the flight module's Normalisation
// (offset = mean, scale = 1 / sqrt(var + eps)).
//
// The image is normalised with ONE offset and scale for all pixels (the flight blob
// carries one pair: weights.hpp), so its statistics are pooled over pixels; altitude and
// vertical velocity each have their own. update() is called between rollouts: a rollout
// uses the statistics frozen at its start, so stored observations and log-probs agree.
#pragma once

#include <vector>

#include "pinpoint/flight/weights.hpp"

namespace pinpoint::ppo {

// Two-pass mean and sum of squared deviations (M2) of x[0..n), n > 0, in double: the
// pooled image statistics and the advantage normalisation share it.
struct MeanM2 {
  double mean, m2;
};
MeanM2 mean_m2(const float* x, long n);

class RunningMeanVar {
 public:
  explicit RunningMeanVar(int dims = 1) : mean_(dims, 0.0), m2_(dims, 0.0) {}
  int dims() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  double mean(int i) const { return mean_[i]; }
  double var(int i) const { return count_ > 0.0 ? m2_[i] / count_ : 1.0; }
  // Adds n samples, row-major [n][dims].
  void update(const float* x, long n);
  // Pooled: every value of x[0..n) is a sample of dimension 0 (dims() must be 1).
  void update_pooled(const float* x, long n);
  // 1 / sqrt(var + eps), 1 before any sample.
  double scale(int i, double eps = 1e-8) const;
  // Checkpoint state: count, per-dimension mean and sum of squared deviations (M2).
  double m2(int i) const { return m2_[i]; }
  // Restores a checkpointed state (mean and m2 of size dims(); throws otherwise).
  void restore(double count, const std::vector<double>& mean, const std::vector<double>& m2);

 private:
  void merge(int i, double n_b, double mean_b, double m2_b);
  double count_ = 0.0;
  std::vector<double> mean_, m2_;
};

struct ObservationNormaliser {
  RunningMeanVar image{1};   // pooled over pixels
  RunningMeanVar vector{2};  // altitude, vertical velocity
  void update(const float* pixels, long n_frames, int pixels_per_frame, const float* alt_vz);
  // The current statistics as the flight blob's normalisation.
  pinpoint::flight::Normalisation frozen() const;
};

}  // namespace pinpoint::ppo

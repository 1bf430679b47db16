// ground/ppo/rollout.hpp - rollout storage and the recurrent minibatch generator.
//
// Storage keeps, per step, the normalised policy inputs (image, altitude/vz), the
// normalised critic inputs, the GRU hidden state the step STARTED from (h_{t-1}; zero at
// an episode start), the action, its log-probability and the critic value at rollout
// time, the two reward streams, and for privileged training the teacher's action on the
// true state and the auxiliary regression targets (zeros when not given); compute()
// adds advantages and value targets.
// Episodes are contiguous; storages of several workers are joined with append() in
// worker order (deterministic for a given seed and worker count).
//
// Windows: every episode is cut into consecutive windows of T steps (the last one
// shorter); a window starts from the stored hidden state of its first step, is padded
// to T steps with valid = 0, and never crosses an episode (keep = 1 throughout).
// Minibatches: the windows, shuffled by the project generator, are dealt into a fixed
// number of minibatches of equal width (empty padding windows fill the last places), so
// every minibatch has the same shape and the batch buffers are allocated once.
#pragma once

#include <cstdint>
#include <vector>

#include "ground/ppo/ppo_loss.hpp"
#include "ground/ppo/returns.hpp"
#include "common/rng.hpp"

namespace pinpoint::ppo {

struct StepRecord {
  const float* image_u;   // [pixels]
  const float* vec_u;     // [flight::kVectorInputs]
  const float* critic_u;  // [critic_inputs]
  const float* h_prev;    // [hidden]
  const float* action;    // [3]
  float logp;
  float value;
  float reward_shaping;
  float reward_terminal;
  const float* teacher = nullptr;     // [3] teacher action (null: zeros)
  const float* aux_target = nullptr;  // [kAuxTargets] (null: zeros)
};

class RolloutStorage {
 public:
  RolloutStorage(int pixels, int critic_inputs, int hidden);

  void begin_episode();
  void add_step(const StepRecord& s);
  // terminated: the episode ended (z crossing / violation); else truncated, with the
  // critic's value of the state after the last step as bootstrap.
  void end_episode(bool terminated, float value_boot);
  void append(const RolloutStorage& other);
  void clear();

  // Advantages and value targets of every episode (returns.hpp); then, if asked, the
  // advantages normalised over all steps.
  void compute(const ReturnsConfig& c, bool normalise_advantages);

  int episodes() const { return static_cast<int>(start_.size()); }
  long steps() const { return static_cast<long>(logp_.size()); }
  long episode_start(int e) const { return start_[e]; }
  int episode_length(int e) const { return len_[e]; }
  bool episode_terminated(int e) const { return terminated_[e] != 0; }
  float episode_bootstrap(int e) const { return boot_[e]; }
  int pixels() const { return P_; }
  int critic_inputs() const { return C_; }
  int hidden() const { return H_; }

  const float* image(long t) const { return image_.data() + t * P_; }
  const float* vec(long t) const { return vec_.data() + t * pinpoint::flight::kVectorInputs; }
  const float* critic(long t) const { return critic_.data() + t * C_; }
  const float* h_prev(long t) const { return h_.data() + t * H_; }
  const float* action(long t) const { return action_.data() + t * 3; }
  const float* teacher(long t) const { return teacher_.data() + t * 3; }
  const float* aux_target(long t) const { return aux_.data() + t * kAuxTargets; }
  float logp(long t) const { return logp_[t]; }
  float value(long t) const { return value_[t]; }
  float advantage(long t) const { return adv_[t]; }
  float value_target(long t) const { return ret_[t]; }
  float reward_shaping(long t) const { return r_shape_[t]; }
  float reward_terminal(long t) const { return r_term_[t]; }

 private:
  int P_, C_, H_;
  std::vector<float> image_, vec_, critic_, h_, action_, teacher_, aux_;
  std::vector<float> logp_, value_, r_shape_, r_term_, adv_, ret_;
  std::vector<long> start_;
  std::vector<int> len_;
  std::vector<char> terminated_;
  std::vector<float> boot_;
  bool open_ = false;
};

struct Window {
  int episode = -1;  // -1: an empty padding window
  int start = 0;     // first step inside the episode
  int length = 0;    // valid steps (<= T)
};

std::vector<Window> make_windows(const RolloutStorage& r, int T);

// Shuffles `windows` (Fisher-Yates with rng) and deals them into `minibatches` groups
// of ceil(n / minibatches) windows, the missing places filled with empty windows.
std::vector<std::vector<Window>> make_minibatches(std::vector<Window> windows, int minibatches, Rng& rng);

// Fills b (resized to T x windows.size(); no allocation when the shape is unchanged).
void fill_batch(const RolloutStorage& r, const std::vector<Window>& windows, int T, WindowBatch<float>& b);

}  // namespace pinpoint::ppo

#include "ground/ppo/rollout.hpp"

#include <algorithm>
#include <stdexcept>

namespace pinpoint::ppo {

RolloutStorage::RolloutStorage(int pixels, int critic_inputs, int hidden) : P_(pixels), C_(critic_inputs), H_(hidden) {}

void RolloutStorage::begin_episode() {
  if (open_) {
    throw std::logic_error("RolloutStorage: begin_episode inside an episode");
  }
  open_ = true;
  start_.push_back(steps());
  len_.push_back(0);
  terminated_.push_back(1);
  boot_.push_back(0.0f);
}

void RolloutStorage::add_step(const StepRecord& s) {
  if (!open_) {
    throw std::logic_error("RolloutStorage: add_step outside an episode");
  }
  image_.insert(image_.end(), s.image_u, s.image_u + P_);
  vec_.insert(vec_.end(), s.vec_u, s.vec_u + pinpoint::flight::kVectorInputs);
  critic_.insert(critic_.end(), s.critic_u, s.critic_u + C_);
  h_.insert(h_.end(), s.h_prev, s.h_prev + H_);
  action_.insert(action_.end(), s.action, s.action + 3);
  if (s.teacher != nullptr) {
    teacher_.insert(teacher_.end(), s.teacher, s.teacher + 3);
  } else {
    teacher_.insert(teacher_.end(), 3, 0.0f);
  }
  if (s.aux_target != nullptr) {
    aux_.insert(aux_.end(), s.aux_target, s.aux_target + kAuxTargets);
  } else {
    aux_.insert(aux_.end(), kAuxTargets, 0.0f);
  }
  logp_.push_back(s.logp);
  value_.push_back(s.value);
  r_shape_.push_back(s.reward_shaping);
  r_term_.push_back(s.reward_terminal);
  adv_.push_back(0.0f);
  ret_.push_back(0.0f);
  ++len_.back();
}

void RolloutStorage::end_episode(bool terminated, float value_boot) {
  if (!open_) {
    throw std::logic_error("RolloutStorage: end_episode outside an episode");
  }
  open_ = false;
  terminated_.back() = terminated ? 1 : 0;
  boot_.back() = value_boot;
  if (len_.back() == 0) {  // an empty episode is dropped
    start_.pop_back();
    len_.pop_back();
    terminated_.pop_back();
    boot_.pop_back();
  }
}

void RolloutStorage::append(const RolloutStorage& o) {
  if (o.P_ != P_ || o.C_ != C_ || o.H_ != H_ || open_ || o.open_) {
    throw std::logic_error("RolloutStorage: append of a different or open storage");
  }
  const long base = steps();
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(image_, o.image_);
  cat(vec_, o.vec_);
  cat(critic_, o.critic_);
  cat(h_, o.h_);
  cat(action_, o.action_);
  cat(teacher_, o.teacher_);
  cat(aux_, o.aux_);
  cat(logp_, o.logp_);
  cat(value_, o.value_);
  cat(r_shape_, o.r_shape_);
  cat(r_term_, o.r_term_);
  cat(adv_, o.adv_);
  cat(ret_, o.ret_);
  for (long s : o.start_) {
    start_.push_back(base + s);
  }
  cat(len_, o.len_);
  cat(terminated_, o.terminated_);
  cat(boot_, o.boot_);
}

void RolloutStorage::clear() {
  for (auto* v : {&image_, &vec_, &critic_, &h_, &action_, &teacher_, &aux_, &logp_, &value_, &r_shape_, &r_term_,
                  &adv_, &ret_, &boot_}) {
    v->clear();
  }
  start_.clear();
  len_.clear();
  terminated_.clear();
  open_ = false;
}

void RolloutStorage::compute(const ReturnsConfig& c, bool normalise) {
  const std::string err = c.validate();
  if (!err.empty()) {
    throw std::invalid_argument("ReturnsConfig: " + err);
  }
  for (int e = 0; e < episodes(); ++e) {
    const long s = start_[e];
    EpisodeRewards er;
    er.shaping = r_shape_.data() + s;
    er.terminal = r_term_.data() + s;
    er.value = value_.data() + s;
    er.T = len_[e];
    er.terminated = terminated_[e] != 0;
    er.value_boot = boot_[e];
    compute_returns(c, er, adv_.data() + s, ret_.data() + s);
  }
  if (normalise) {
    normalise_advantages(adv_.data(), steps());
  }
}

std::vector<Window> make_windows(const RolloutStorage& r, int T) {
  std::vector<Window> w;
  for (int e = 0; e < r.episodes(); ++e) {
    const int L = r.episode_length(e);
    for (int s = 0; s < L; s += T) {
      w.push_back(Window{e, s, std::min(T, L - s)});
    }
  }
  return w;
}

std::vector<std::vector<Window>> make_minibatches(std::vector<Window> windows, int minibatches, Rng& rng) {
  const std::size_t n = windows.size();
  for (std::size_t i = n; i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.uniform_index(i));
    std::swap(windows[i - 1], windows[j]);
  }
  const std::size_t M = static_cast<std::size_t>(std::max(1, minibatches));
  const std::size_t width = (n + M - 1) / M;
  std::vector<std::vector<Window>> out;
  for (std::size_t m = 0; m < M && m * width < n; ++m) {
    std::vector<Window> mb;
    for (std::size_t k = 0; k < width; ++k) {
      const std::size_t i = m * width + k;
      mb.push_back(i < n ? windows[i] : Window{});
    }
    out.push_back(std::move(mb));
  }
  return out;
}

void fill_batch(const RolloutStorage& r, const std::vector<Window>& windows, int T, WindowBatch<float>& b) {
  const int B = static_cast<int>(windows.size());
  if (b.T != T || b.B != B || b.critic.rows() != r.critic_inputs()) {
    b.resize(T, B, r.critic_inputs());
  }
  const int P = r.pixels();
  const int C = r.critic_inputs();
  const int H = r.hidden();
  b.keep.setOnes();
  for (int w = 0; w < B; ++w) {
    const Window& win = windows[w];
    const long s0 = win.episode >= 0 ? r.episode_start(win.episode) + win.start : 0;
    if (win.episode >= 0) {
      const float* h = r.h_prev(s0);
      for (int i = 0; i < H; ++i) b.h0(i, w) = h[i];
    } else {
      b.h0.col(w).setZero();
    }
    for (int t = 0; t < T; ++t) {
      const Eigen::Index c = static_cast<Eigen::Index>(t) * B + w;
      if (t < win.length) {
        const long s = s0 + t;
        const float* im = r.image(s);
        for (int i = 0; i < P; ++i) b.image(i, c) = im[i];
        for (int i = 0; i < pinpoint::flight::kVectorInputs; ++i) b.vec(i, c) = r.vec(s)[i];
        const float* cr = r.critic(s);
        for (int i = 0; i < C; ++i) b.critic(i, c) = cr[i];
        for (int i = 0; i < 3; ++i) b.action(i, c) = r.action(s)[i];
        for (int i = 0; i < 3; ++i) b.teacher(i, c) = r.teacher(s)[i];
        for (int i = 0; i < kAuxTargets; ++i) b.aux_target(i, c) = r.aux_target(s)[i];
        b.logp_old(0, c) = r.logp(s);
        b.adv(0, c) = r.advantage(s);
        b.ret(0, c) = r.value_target(s);
        b.valid(0, c) = 1.0f;
      } else {
        b.image.col(c).setZero();
        b.vec.col(c).setZero();
        b.critic.col(c).setZero();
        b.action.col(c).setZero();
        b.teacher.col(c).setZero();
        b.aux_target.col(c).setZero();
        b.logp_old(0, c) = 0.0f;
        b.adv(0, c) = 0.0f;
        b.ret(0, c) = 0.0f;
        b.valid(0, c) = 0.0f;
      }
    }
  }
}

}  // namespace pinpoint::ppo

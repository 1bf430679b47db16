#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <limits>
#include <mutex>

#include "app/guidance_setup.hpp"
#include "common/error.hpp"
#include "python/env.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint::python {

// The pool hands a step to its workers and collects them with a spin-then-block
// handshake: each side first polls an atomic for a short while (kSpinFor) and only then
// sleeps on the condition variable. A pool that always slept did not scale (0.95 x on
// two threads for 16 environments; spinning: 1.85 x, docs/python.md): a sleeping thread
// must be woken by the kernel, most likely slow here because waking an idle vCPU goes
// through the hypervisor, against a batch share of 80 us (16 environments at 10 us on
// two threads). Between two step() calls the Python side takes tens of microseconds,
// which the spin covers. Spinning only while the pool has no more threads than cores.
constexpr auto kSpinFor = std::chrono::microseconds(300);

struct BlockPool::Shared {
  std::mutex mutex;
  std::condition_variable go, finished;
  std::atomic<uint64_t> generation{0};
  std::atomic<int> pending{0};
  std::atomic<bool> stop{false};
  bool spin = true;
  const std::function<void(size_t, size_t)>* job = nullptr;
  std::exception_ptr error;
};

namespace {
// Polls ready() for up to kSpinFor (when spinning is on); whether it became true.
template <class Ready>
bool spin_until(bool spin, const Ready& ready) {
  if (!spin) return ready();
  const auto until = std::chrono::steady_clock::now() + kSpinFor;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    if (std::chrono::steady_clock::now() > until) return ready();
  }
}
}  // namespace

BlockPool::BlockPool(int threads, size_t n)
    : threads_(std::max(1, std::min(threads, static_cast<int>(std::max<size_t>(n, 1))))),
      n_(n),
      shared_(std::make_unique<Shared>()) {
  shared_->spin = threads_ <= static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int t = 1; t < threads_; ++t) {
    pool_.emplace_back([this, t]() {
      Shared& s = *shared_;
      uint64_t seen = 0;
      auto ready = [&]() {
        return s.stop.load(std::memory_order_acquire) || s.generation.load(std::memory_order_acquire) != seen;
      };
      for (;;) {
        if (!spin_until(s.spin, ready)) {
          std::unique_lock<std::mutex> lock(s.mutex);
          s.go.wait(lock, ready);
        }
        if (s.stop.load(std::memory_order_acquire)) return;
        seen = s.generation.load(std::memory_order_acquire);
        block(t);
        if (s.pending.fetch_sub(1, std::memory_order_acq_rel) == 1) {
          std::lock_guard<std::mutex> lock(s.mutex);  // the waiter checks pending under it
          s.finished.notify_one();
        }
      }
    });
  }
}

BlockPool::~BlockPool() {
  {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->stop.store(true, std::memory_order_release);
  }
  shared_->go.notify_all();
  for (auto& t : pool_) t.join();
}

void BlockPool::block(int t) {
  const size_t begin = n_ * static_cast<size_t>(t) / static_cast<size_t>(threads_);
  const size_t end = n_ * static_cast<size_t>(t + 1) / static_cast<size_t>(threads_);
  try {
    if (begin < end) (*shared_->job)(begin, end);
  } catch (...) {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    if (!shared_->error) shared_->error = std::current_exception();
  }
}

void BlockPool::run(const std::function<void(size_t, size_t)>& job) {
  Shared& s = *shared_;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.job = &job;
    s.error = nullptr;
    s.pending.store(threads_ - 1, std::memory_order_relaxed);
    s.generation.fetch_add(1, std::memory_order_release);
  }
  s.go.notify_all();
  block(0);
  auto done = [&]() { return s.pending.load(std::memory_order_acquire) == 0; };
  if (!spin_until(s.spin, done)) {
    std::unique_lock<std::mutex> lock(s.mutex);
    s.finished.wait(lock, done);
  }
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.error) std::rethrow_exception(s.error);
}

// One step's output arrays, allocated under the GIL and filled by the workers through
// raw pointers (each worker writes only the rows of its own environments).
struct VecEnv::Batch {
  py::array_t<float> frame;
  py::array_t<double> altimeter, sun, t, reward, r, v, m, thrust;
  py::array_t<bool> valid, terminated, truncated, final_success;
  py::array_t<int64_t> episode, final_episode;
  py::array_t<double> final_pos, final_vel, final_fuel, final_tf, final_reward;
  py::array_t<uint32_t> final_violations;
  Batch(py::ssize_t n, py::ssize_t s)
      : frame({n, s, s}),
        altimeter({n, py::ssize_t{2}}),
        sun({n, py::ssize_t{3}}),
        t(n),
        reward(n),
        r({n, py::ssize_t{3}}),
        v({n, py::ssize_t{3}}),
        m(n),
        thrust({n, py::ssize_t{3}}),
        valid(n),
        terminated(n),
        truncated(n),
        final_success(n),
        episode(n),
        final_episode(n),
        final_pos(n),
        final_vel(n),
        final_fuel(n),
        final_tf(n),
        final_reward(n),
        final_violations(n) {}
  // Pointers taken while the GIL is held.
  float* pix = nullptr;
  double *alt = nullptr, *sd = nullptr, *tt = nullptr, *rew = nullptr, *rr = nullptr, *vv = nullptr, *mm = nullptr,
         *th = nullptr;
  bool *val = nullptr, *term = nullptr, *trunc = nullptr, *fsucc = nullptr;
  int64_t *ep = nullptr, *fep = nullptr;
  double *fpos = nullptr, *fvel = nullptr, *ffuel = nullptr, *ftf = nullptr, *frew = nullptr;
  uint32_t* fviol = nullptr;
  // Row i's reward and thrust of step r, and when the episode ended its outcome (NaN, -1
  // or 0 in the final_* rows of the environments still flying).
  void step_outcome(size_t i, const StepResult& r, const EpisodeRecord& rec) {
    rew[i] = r.reward;
    for (int k = 0; k < 3; ++k) th[3 * i + k] = r.info.thrust_n[k];
    const bool done = r.done;
    const bool cut = done && python::truncated(rec);  // the free function, not the member array
    term[i] = done && !cut;
    trunc[i] = cut;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    fep[i] = done ? rec.scenario.id : -1;
    fpos[i] = done ? rec.pos_err_m : nan;
    fvel[i] = done ? rec.vel_err_mps : nan;
    ffuel[i] = done ? rec.fuel_kg : nan;
    ftf[i] = done ? rec.tf_s : nan;
    frew[i] = done ? rec.total_reward : nan;
    fsucc[i] = done && rec.success;
    fviol[i] = done ? rec.violations : 0;
  }
  // step()'s info: the state, the thrust and the final_* outcomes.
  py::dict step_info() const {
    py::dict info = state_info();
    info["thrust_n"] = thrust;
    info["final_episode"] = final_episode;
    info["final_pos_err_m"] = final_pos;
    info["final_vel_err_mps"] = final_vel;
    info["final_fuel_kg"] = final_fuel;
    info["final_tf_s"] = final_tf;
    info["final_total_reward"] = final_reward;
    info["final_success"] = final_success;
    info["final_violations"] = final_violations;
    return info;
  }
  // info's episode ids and true states (reset and step).
  py::dict state_info() const {
    py::dict info;
    info["episode"] = episode;
    info["r_m"] = r;
    info["v_mps"] = v;
    info["m_kg"] = m;
    return info;
  }
  void take_pointers() {
    pix = frame.mutable_data();
    alt = altimeter.mutable_data();
    sd = sun.mutable_data();
    tt = t.mutable_data();
    rew = reward.mutable_data();
    rr = r.mutable_data();
    vv = v.mutable_data();
    mm = m.mutable_data();
    th = thrust.mutable_data();
    val = valid.mutable_data();
    term = terminated.mutable_data();
    trunc = truncated.mutable_data();
    fsucc = final_success.mutable_data();
    ep = episode.mutable_data();
    fep = final_episode.mutable_data();
    fpos = final_pos.mutable_data();
    fvel = final_vel.mutable_data();
    ffuel = final_fuel.mutable_data();
    ftf = final_tf.mutable_data();
    frew = final_reward.mutable_data();
    fviol = final_violations.mutable_data();
  }
};

VecEnv::VecEnv(int n, const py::object& config, const py::object& seed, int threads)
    : config_(config_from(config)), seed_(seed_from(seed, "seed")) {
  if (n < 1) throw InputError("n: the number of environments must be >= 1, got " + std::to_string(n));
  if (threads < 0) throw InputError("threads: must be >= 0 (0: all cores), got " + std::to_string(threads));
  constexpr int kMaxEnvs = 1 << 16;  // a batch beyond this is a mistake (each environment holds its sensors)
  if (n > kMaxEnvs)
    throw InputError("n: at most " + std::to_string(kMaxEnvs) + " environments, got " + std::to_string(n));
  world_ = module_worlds().world(config_);
  const EnvironmentFactory make = environment_factory(world_);
  for (int i = 0; i < n; ++i) envs_.push_back(make());
  episodes_started_.assign(static_cast<size_t>(n), 0);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  pool_ = std::make_unique<BlockPool>(threads > 0 ? threads : hw, envs_.size());
}

void VecEnv::start_episode(size_t i) {
  const auto n = static_cast<int64_t>(envs_.size());
  const int64_t id = static_cast<int64_t>(i) + n * episodes_started_[i]++;
  envs_[i]->reset(batch_scenario(config_, seed_, id), episode_noise_seed(seed_, id));
}

void VecEnv::write(size_t i, Batch& b) const {
  const Environment& e = *envs_[i];
  const Observation& o = e.observation();
  const size_t px = static_cast<size_t>(config_.camera.enabled ? config_.camera.size * config_.camera.size : 0);
  if (px > 0) std::memcpy(b.pix + i * px, o.camera.pixels.data(), px * sizeof(float));
  for (int k = 0; k < 3; ++k) b.sd[3 * i + k] = o.camera.sun_dir[k];
  b.alt[2 * i] = o.altimeter.altitude_m;
  b.alt[2 * i + 1] = o.altimeter.vz_mps;
  b.val[i] = o.altimeter.valid;
  b.tt[i] = o.t_s;
  b.ep[i] = e.scenario().id;
  for (int k = 0; k < 3; ++k) {
    b.rr[3 * i + k] = o.truth.r_m[k];
    b.vv[3 * i + k] = o.truth.v_mps[k];
  }
  b.mm[i] = o.truth.m_kg;
}

namespace {
py::dict batch_obs(bool camera, py::array frame, py::array sun, py::array alt, py::array valid, py::array t) {
  py::dict obs;
  if (camera) {
    obs["frame"] = frame;
    obs["sun_dir"] = sun;
  }
  obs["altimeter"] = alt;
  obs["altimeter_valid"] = valid;
  obs["t"] = t;
  return obs;
}
}  // namespace

py::tuple VecEnv::reset(const py::object& seed) {
  if (!seed.is_none()) seed_ = seed_from(seed, "seed");
  std::fill(episodes_started_.begin(), episodes_started_.end(), 0);
  const auto n = static_cast<py::ssize_t>(envs_.size());
  Batch b(n, config_.camera.enabled ? config_.camera.size : 0);
  b.take_pointers();
  {
    py::gil_scoped_release release;
    pool_->run([&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        start_episode(i);
        write(i, b);
      }
    });
  }
  py::dict info = b.state_info();
  return py::make_tuple(batch_obs(config_.camera.enabled, b.frame, b.sun, b.altimeter, b.valid, b.t), info);
}

namespace {
using Actions = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The thrust commands as an (n, 3) array of finite numbers, or a ValueError naming what came.
Actions checked_actions(const py::object& actions, py::ssize_t n) {
  Actions a;
  try {
    a = Actions::ensure(actions);
  } catch (const py::error_already_set&) {}
  if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3) {
    throw InputError(
        "actions: expected thrust commands of shape (" + std::to_string(n) + ", 3) [N], got " +
        (a ? "shape " + std::string(py::repr(a.attr("shape"))) : std::string(py::repr(actions.get_type()))));
  }
  const double* cmd = a.data();
  for (py::ssize_t k = 0; k < 3 * n; ++k) {
    if (!std::isfinite(cmd[k])) throw InputError("actions: row " + std::to_string(k / 3) + " is not finite");
  }
  return a;
}
}  // namespace

py::tuple VecEnv::step(const py::object& actions) {
  const auto n = static_cast<py::ssize_t>(envs_.size());
  const Actions a = checked_actions(actions, n);
  const double* cmd = a.data();
  for (const auto& e : envs_) {
    if (e->done()) throw std::runtime_error("step: call reset() first");
  }
  Batch b(n, config_.camera.enabled ? config_.camera.size : 0);
  b.take_pointers();
  {
    py::gil_scoped_release release;
    pool_->run([&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        Environment& e = *envs_[i];
        const StepResult r = e.step(Vec3(cmd[3 * i], cmd[3 * i + 1], cmd[3 * i + 2]));
        b.step_outcome(i, r, e.record());
        if (r.done) start_episode(i);  // same-step reset: the obs below is the next episode's first
        write(i, b);
      }
    });
  }
  return py::make_tuple(batch_obs(config_.camera.enabled, b.frame, b.sun, b.altimeter, b.valid, b.t), b.reward,
                        b.terminated, b.truncated, b.step_info());
}

py::object VecEnv::render() const {
  if (!config_.camera.enabled) throw std::runtime_error("render: the camera is disabled (camera.enabled = false)");
  const auto n = static_cast<py::ssize_t>(envs_.size());
  const int s = config_.camera.size;
  py::array_t<float> frames({n, py::ssize_t{s}, py::ssize_t{s}});
  float* out = frames.mutable_data();
  for (const auto& e : envs_) {
    const std::vector<float>& p = e->observation().camera.pixels;
    if (p.size() != static_cast<size_t>(s * s)) throw std::runtime_error("render: call reset() first");
    out = std::copy(p.begin(), p.end(), out);
  }
  return std::move(frames);
}

}  // namespace pinpoint::python

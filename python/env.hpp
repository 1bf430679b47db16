// python/env.hpp - the simulator's Environment for Python, one (Env) or a batch stepped
// in C++ threads (VecEnv), both over the world `pinpoint eval` builds (module_worlds():
// terrain, camera, altimeter) and numbering their episodes as it does: under master seed
// S, episode k is scenario k of `pinpoint eval --episodes N --seed S` (batch_scenario)
// with the sensor noise of episode_noise_seed(S, k), so a policy flown here episode by
// episode reproduces the command line's records bit for bit.
#pragma once
#include <pybind11/pybind11.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "python/convert.hpp"
#include "sim/camera/camera_sensor.hpp"
#include "sim/environment.hpp"
#include "sim/world.hpp"

namespace pinpoint::python {

// One episode of the Gymnasium API: reset() -> (obs, info), step(thrust) -> (obs,
// reward, terminated, truncated, info). obs is what a policy may see (convert.hpp
// observation_dict); info holds the true state, the scenario and the step's details.
class Env {
 public:
  Env(const py::object& config, const py::object& seed);
  // seed: a new master seed (episodes count from 0 again); options: {"episode": k} flies
  // episode k, {"scenario": dict} that scenario (noise of its id); else the next episode.
  py::tuple reset(const py::object& seed, const py::object& options);
  py::tuple step(const py::object& action);
  py::object render() const;
  const Config& config() const { return config_; }
  uint64_t seed() const { return seed_; }

 private:
  py::dict info() const;

  Config config_;
  std::shared_ptr<const World> world_;
  std::unique_ptr<Environment> env_;
  const CameraSensor* camera_ = nullptr;  // owned by env_; null without the camera
  uint64_t seed_ = 0;
  int64_t next_episode_ = 0;
  bool started_ = false;
};

// A fixed pool of worker threads running one job over contiguous blocks of [0, n); the
// calling thread takes the first block. An exception in any block is rethrown by run().
class BlockPool {
 public:
  BlockPool(int threads, size_t n);
  ~BlockPool();
  BlockPool(const BlockPool&) = delete;
  BlockPool& operator=(const BlockPool&) = delete;
  void run(const std::function<void(size_t begin, size_t end)>& job);
  int threads() const { return threads_; }

 private:
  struct Shared;
  void block(int t);
  int threads_;
  size_t n_;
  std::unique_ptr<Shared> shared_;
  std::vector<std::thread> pool_;
};

// n environments stepped together in C++ threads (the GIL released), numpy batches in
// and out. Environment i flies episodes i, i + n, i + 2n, ... of the master seed, whatever
// the thread count (the same bits with any `threads`); a finished episode is reset in
// the same step (its record in info["final_*"], obs already the next episode's first).
class VecEnv {
 public:
  VecEnv(int n, const py::object& config, const py::object& seed, int threads);
  py::tuple reset(const py::object& seed);
  py::tuple step(const py::object& actions);
  py::object render() const;
  int size() const { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_->threads(); }
  const Config& config() const { return config_; }

 private:
  struct Batch;
  void start_episode(size_t i);
  void write(size_t i, Batch& b) const;

  Config config_;
  std::shared_ptr<const World> world_;
  std::vector<std::unique_ptr<Environment>> envs_;
  std::vector<int64_t> episodes_started_;  // per environment
  uint64_t seed_ = 0;
  std::unique_ptr<BlockPool> pool_;
};

void bind_env(py::module_& m);

}  // namespace pinpoint::python

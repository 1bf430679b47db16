// python/guidance.hpp - guidance laws, the fuel optimum, the scenario generator and the
// collector's rollout for Python (guidance.cpp says how each is reached).
#pragma once
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "python/convert.hpp"
#include "sim/guidance.hpp"

namespace pinpoint::python {

// The guidance `pinpoint eval --guidance name --weights W --arith A` flies, one instance.
class PyGuidance {
 public:
  PyGuidance(const std::string& name, const py::object& config, const py::object& weights, const std::string& arith);
  // The start of an episode (a recurrent state cleared); scenario: the episode's dict
  // (the informed laws read the failure from it), None for the others.
  void reset(const py::object& scenario);
  // obs (and info, for the laws on the true state) of Env -> (thrust (3,) float64 [N,
  // target frame], flight status word or None when the law is not the flight module).
  py::tuple step(const py::object& obs, const py::object& info);
  const std::string& label() const { return label_; }
  bool needs_camera() const { return needs_camera_; }
  bool flies_truth() const { return flies_truth_; }

 private:
  Config config_;
  std::unique_ptr<Guidance> guidance_;
  std::string label_;
  bool needs_camera_ = false;
  bool flies_truth_ = false;
  bool started_ = false;
};

// The fuel-optimal descent of one scenario (dict), as `pinpoint optimal` solves it.
py::dict optimal(const py::object& scenario, const py::object& config);
// Scenarios first .. first + count - 1 of `pinpoint eval --seed seed` (dicts).
py::list scenarios(int64_t count, const py::object& seed, const py::object& config, int64_t first);

// The training collector's rollout on `threads` workers (bench_train's image-mode
// rollout with the camera): the C++ reference of the VecEnv speed benchmark.
class CollectorBench {
 public:
  explicit CollectorBench(int threads);
  ~CollectorBench();
  // `episodes` more episodes: {"steps", "wall_s", "inference_s", "render_s"}.
  py::dict collect(int episodes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int64_t first_ = 0;
};

}  // namespace pinpoint::python

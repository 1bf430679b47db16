// The guidance laws for Python through the one path `pinpoint eval --guidance NAME
// [--weights X] [--arith A]` takes (app/guidance_setup.hpp): the flight module with the
// shipped or given weights, ZEM/ZEV, the adaptive and terrain-relative laws. Nothing of
// flight/ is bound directly, so the binding follows whatever inputs the flight module
// takes behind FlightPolicyGuidance. Also the fuel optimum, the scenario generator and
// the training collector's rollout (the reference of the speed benchmark).
#include "python/guidance.hpp"

#include <chrono>

#include "bridge/flight_policy.hpp"
#include "app/guidance_setup.hpp"
#include "common/error.hpp"
#include "ground/train/collector.hpp"
#include "ground/train/env_factory.hpp"
#include "sim/optimal/fuel_optimal.hpp"

namespace pinpoint::python {

namespace {
std::string weights_path(const py::object& weights) {
  if (weights.is_none()) return "";
  py::object os = py::module_::import("os");
  if (!py::isinstance<py::str>(weights) && !py::isinstance(weights, os.attr("PathLike"))) {
    throw InputError("weights: expected None (the shipped weights) or a file path, got " +
                     std::string(py::repr(weights.get_type())));
  }
  const std::string path = py::str(os.attr("fspath")(weights));
  if (path.empty()) throw InputError("weights: an empty path (None flies the shipped weights)");
  return path;
}
}  // namespace

PyGuidance::PyGuidance(const std::string& name, const py::object& config, const py::object& weights,
                       const std::string& arith)
    : config_(config_from(config)) {
  const GuidanceSetup setup = guidance_setup(name, config_, arith, weights_path(weights), module_worlds());
  if (setup.needs_camera && !config_.camera.enabled) {
    throw InputError("config: camera.enabled = false, but " + setup.label + " needs camera frames");
  }
  label_ = setup.label;
  needs_camera_ = setup.needs_camera;
  // What needs no camera flies the true state (ZEM/ZEV, the adaptive law, a state-mode
  // checkpoint) and reads it from info["state"]; the flight network and the
  // terrain-relative navigation see only the sensors.
  flies_truth_ = !setup.needs_camera;
  guidance_ = setup.make();
}

void PyGuidance::reset(const py::object& scenario) {
  guidance_->reset(scenario.is_none() ? Scenario{} : scenario_from(scenario, "scenario"));
  started_ = true;
}

py::tuple PyGuidance::step(const py::object& obs, const py::object& info) {
  if (!started_) throw std::runtime_error("step: call reset() first (the start of an episode)");
  if (flies_truth_ && info.is_none()) {
    throw InputError("info: " + label_ + " flies the true state; pass the info of Env.reset/Env.step");
  }
  const Observation o = observation_from(obs, info);
  if (needs_camera_ && o.camera.size == 0) throw InputError("obs.frame: " + label_ + " needs the camera frame");
  Vec3 cmd;
  {
    py::gil_scoped_release release;
    cmd = guidance_->command_n(o);
  }
  py::array_t<double> thrust(3);
  for (int i = 0; i < 3; ++i) thrust.mutable_at(i) = cmd[i];
  const auto* flight = dynamic_cast<const FlightPolicyGuidance*>(guidance_.get());
  return py::make_tuple(thrust, flight ? py::object(py::int_(flight->last_status())) : py::object(py::none()));
}

py::dict optimal(const py::object& scenario, const py::object& config) {
  const Config c = config_from(config);
  const Scenario s = scenario_from(scenario, "scenario");
  const DescentProblem p = descent_problem(c, s);
  OptimalTrajectory t;
  {
    py::gil_scoped_release release;
    t = solve_fuel_optimal(p, OptimalOptions{});  // the options of `pinpoint optimal` and eval
  }
  return optimal_dict(t, p.exhaust_velocity_mps);
}

py::list scenarios(int64_t count, const py::object& seed, const py::object& config, int64_t first) {
  if (count < 0) throw InputError("count: must be >= 0, got " + std::to_string(count));
  if (first < 0) throw InputError("first: must be >= 0, got " + std::to_string(first));
  const Config c = config_from(config);
  const uint64_t s = seed_from(seed, "seed");
  py::list out;
  for (int64_t i = first; i < first + count; ++i) out.append(scenario_dict(batch_scenario(c, s, i)));
  return out;
}

struct CollectorBench::Impl {
  std::unique_ptr<train::Agent> agent;
  std::unique_ptr<train::Collector> collector;
};

CollectorBench::CollectorBench(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads < 1) throw InputError("threads: must be >= 1, got " + std::to_string(threads));
  // bench_train's BM_RolloutImageCamera: the embedded defaults, image mode with the
  // camera, a freshly initialised agent, the trainer's own environments.
  const Config world;
  train::TrainConfig tc;
  tc.mode = train::Mode::kImage;
  impl_->agent = std::make_unique<train::Agent>(tc, 1);
  impl_->collector =
      std::make_unique<train::Collector>(world, train::training_environment_factory(world, tc.mode), tc.mode, threads);
}

CollectorBench::~CollectorBench() = default;

py::dict CollectorBench::collect(int episodes) {
  if (episodes < 1) throw InputError("episodes: must be >= 1, got " + std::to_string(episodes));
  const train::Collection c = [&]() {
    py::gil_scoped_release release;
    return impl_->collector->collect(*impl_->agent, 1, 0x62656e63ULL, first_, episodes);
  }();
  first_ += episodes;
  py::dict d;
  d["steps"] = c.steps();
  d["wall_s"] = c.timing.wall_s;
  d["inference_s"] = c.timing.inference_s;
  d["render_s"] = c.timing.render_s;
  return d;
}

}  // namespace pinpoint::python

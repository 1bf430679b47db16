#include "python/env.hpp"

#include <cstring>

#include "app/guidance_setup.hpp"
#include "common/error.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint::python {

Env::Env(const py::object& config, const py::object& seed)
    : config_(config_from(config)), seed_(seed_from(seed, "seed")) {
  // The world of `pinpoint eval` (shared with every environment and guidance of the same
  // configuration alive in this process); the camera is kept to report its conditions.
  world_ = module_worlds().world(config_);
  const CameraSensor** camera = &camera_;
  env_ = environment_factory(world_, [camera](std::unique_ptr<Sensor> s) {
    if (const auto* c = dynamic_cast<const CameraSensor*>(s.get())) *camera = c;
    return s;
  })();
}

py::dict Env::info() const {
  py::dict d;
  d["episode"] = env_->scenario().id;
  d["t_s"] = env_->time_s();
  d["state"] = state_dict(env_->observation().truth);
  d["scenario"] = scenario_dict(env_->scenario());
  if (camera_) {
    const CameraConditions& c = camera_->conditions();
    py::dict cam;
    cam["sun_elevation_deg"] = c.sun_elevation_deg;
    cam["sun_azimuth_deg"] = c.sun_azimuth_deg;
    cam["gain"] = c.gain;
    cam["noise_sigma"] = c.noise_sigma;
    cam["boresight_x_deg"] = c.boresight_x_deg;
    cam["boresight_y_deg"] = c.boresight_y_deg;
    d["camera"] = cam;
  }
  return d;
}

py::tuple Env::reset(const py::object& seed, const py::object& options) {
  if (!seed.is_none()) {
    seed_ = seed_from(seed, "seed");
    next_episode_ = 0;
  }
  Scenario scenario;
  bool chosen = false;
  if (!options.is_none()) {
    if (!py::isinstance<py::dict>(options)) throw InputError("options: expected a dict or None");
    for (const auto& kv : py::reinterpret_borrow<py::dict>(options)) {
      const std::string key = py::str(kv.first);
      if (key == "episode") {
        const int64_t k = int_from(kv.second, "options.episode");
        if (k < 0) throw InputError("options.episode: must be >= 0, got " + std::to_string(k));
        scenario = batch_scenario(config_, seed_, k);
        next_episode_ = k + 1;
      } else if (key == "scenario") {
        scenario = scenario_from(kv.second, "options.scenario");
      } else {
        throw InputError("options: unknown key '" + key + "' (known: episode, scenario)");
      }
      if (chosen) throw InputError("options: give 'episode' or 'scenario', not both");
      chosen = true;
    }
  }
  if (!chosen) scenario = batch_scenario(config_, seed_, next_episode_++);
  started_ = false;  // until the new episode has started
  try {
    env_->reset(scenario, episode_noise_seed(seed_, scenario.id));
  } catch (const InputError& e) {
    // A caller's scenario that starts beyond the terrain model, say.
    throw InputError(std::string(chosen ? "options.scenario: " : "reset: ") + e.what());
  }
  started_ = true;
  return py::make_tuple(observation_dict(env_->observation()), info());
}

py::tuple Env::step(const py::object& action) {
  if (!started_ || env_->done()) {
    throw std::runtime_error(started_ ? "step: the episode has ended; call reset()" : "step: call reset() first");
  }
  const Vec3 thrust = vec3_from(action, "action");
  double reward = 0.0;
  bool done = false;
  StepInfo step_info;
  {
    py::gil_scoped_release release;
    const StepResult r = env_->step(thrust);
    reward = r.reward;
    done = r.done;
    step_info = r.info;
  }
  py::dict i = info();
  for (const auto& kv : step_info_dict(step_info)) i[kv.first] = kv.second;
  const bool cut = done && truncated(env_->record());
  if (done) i["record"] = record_dict(env_->record());
  return py::make_tuple(observation_dict(env_->observation()), reward, done && !cut, cut, i);
}

py::object Env::render() const {
  if (!config_.camera.enabled) throw std::runtime_error("render: the camera is disabled (camera.enabled = false)");
  if (!started_) throw std::runtime_error("render: call reset() first");
  const CameraFrame& f = env_->observation().camera;
  py::array_t<float> frame({f.size, f.size});
  std::memcpy(frame.mutable_data(), f.pixels.data(), f.pixels.size() * sizeof(float));
  return std::move(frame);
}

}  // namespace pinpoint::python

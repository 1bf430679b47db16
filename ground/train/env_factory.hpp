// ground/train/env_factory.hpp - the environments the trainer flies in: the world of
// sim/world.hpp (terrain shared by all workers, radar altimeter, and the camera when
// config.camera.enabled and the mode is image) with every sensor timed.
//
// Every sensor is wrapped in a TimedSensor that adds the wall time of measure() to a
// per-thread counter (sensor_seconds_this_thread()): the trainer's "render" time is that
// counter, measured, not estimated (the camera dominates it; the altimeter is a few
// Embree rays).
#pragma once
#include <functional>
#include <string>

#include <memory>

#include "ground/train/train_config.hpp"
#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/sensor.hpp"

namespace pinpoint::train {

// Seconds spent in sensor measure() calls on the calling thread (monotonic counter).
double& sensor_seconds_this_thread();

class TimedSensor final : public Sensor {
 public:
  explicit TimedSensor(std::unique_ptr<Sensor> inner) : inner_(std::move(inner)) {}
  void reset(Rng& rng) override { inner_->reset(rng); }
  void measure(const SensorContext& ctx, Rng& rng, Observation& obs) override;

 private:
  std::unique_ptr<Sensor> inner_;
};

// Builds the shared terrain (and the camera's renderer) once and hands the one-line
// description of the world to `describe`, if given (the caller prints it, with its own
// prefix). State mode never renders: its policy does not look at the camera, so the
// environments are built with the camera disabled whatever config.camera.enabled says.
EnvironmentFactory training_environment_factory(const Config& config, Mode mode,
                                                const std::function<void(const std::string&)>& describe = {});
// Flat ground, altimeter only (tests and quick runs: no terrain to build).
EnvironmentFactory flat_environment_factory(const Config& config);

}  // namespace pinpoint::train

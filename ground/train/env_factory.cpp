#include "ground/train/env_factory.hpp"

#include <chrono>

#include "sim/altimeter.hpp"
#include "sim/environment.hpp"
#include "sim/world.hpp"

namespace pinpoint::train {

double& sensor_seconds_this_thread() {
  thread_local double s = 0.0;
  return s;
}

void TimedSensor::measure(const SensorContext& ctx, Rng& rng, Observation& obs) {
  const auto t0 = std::chrono::steady_clock::now();
  inner_->measure(ctx, rng, obs);
  sensor_seconds_this_thread() += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

EnvironmentFactory training_environment_factory(const Config& config, Mode mode,
                                                const std::function<void(const std::string&)>& describe) {
  Config c = config;
  if (mode == Mode::kState) c.camera.enabled = false;  // the state policy never looks at the camera
  const std::shared_ptr<const World> world = make_world(c);
  const char* const no_camera =
      mode == Mode::kState ? "; no camera (state mode)" : "; no camera (camera.enabled = false)";
  if (describe) describe(world->describe() + (world->renderer ? "" : no_camera));
  return environment_factory(world, [](std::unique_ptr<Sensor> s) -> std::unique_ptr<Sensor> {
    return std::make_unique<TimedSensor>(std::move(s));
  });
}

EnvironmentFactory flat_environment_factory(const Config& config) {
  std::shared_ptr<const Surface> surface = flat_surface(config);
  return [config, surface]() {
    std::vector<std::unique_ptr<Sensor>> sensors;
    for (auto& s : default_sensors(config)) sensors.push_back(std::make_unique<TimedSensor>(std::move(s)));
    return std::make_unique<Environment>(config, surface, std::move(sensors));
  };
}

}  // namespace pinpoint::train

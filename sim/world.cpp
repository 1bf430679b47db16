#include "sim/world.hpp"

#include <cstdio>

#include "sim/altimeter.hpp"
#include "sim/camera/camera_sensor.hpp"

namespace pinpoint {

std::string World::describe() const {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "terrain: %s; %.2f s + BVH %.2f s", terrain_setup.description.c_str(), terrain_setup.load_s,
                        terrain_setup.bvh_s);
  if (renderer && n > 0 && static_cast<size_t>(n) < sizeof buf) {
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), "; camera %s %dx%d, radiance map %.2f s", renderer->name(),
                  config.camera.size, config.camera.size, render_setup.radiance_map_s);
  }
  return buf;
}

std::shared_ptr<const World> make_world(const Config& config) {
  auto w = std::make_shared<World>();
  w->config = config;
  w->terrain = make_terrain(config, &w->terrain_setup);
  if (config.camera.enabled) {
    w->renderer = make_renderer(config.camera.renderer, w->terrain, config.camera, &w->render_setup);
  }
  return w;
}

EnvironmentFactory environment_factory(std::shared_ptr<const World> world, SensorWrapper wrap) {
  return [world, wrap]() {
    auto add = [&wrap](std::vector<std::unique_ptr<Sensor>>& v, std::unique_ptr<Sensor> s) {
      v.push_back(wrap ? wrap(std::move(s)) : std::move(s));
    };
    std::vector<std::unique_ptr<Sensor>> sensors;
    add(sensors, std::make_unique<RadarAltimeter>(world->config.altimeter));
    if (world->renderer) add(sensors, std::make_unique<CameraSensor>(world->renderer, world->config.camera));
    return std::make_unique<Environment>(world->config, world->terrain, std::move(sensors));
  };
}

}  // namespace pinpoint

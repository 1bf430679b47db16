#include "sim/world.hpp"

#include <cstdio>
#include <cstring>

#include "sim/altimeter.hpp"
#include "sim/camera/camera_sensor.hpp"

namespace pinpoint {

std::string World::describe() const {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "terrain: %s; %.2f s + BVH %.2f s", terrain_setup.description.c_str(),
                        terrain_setup.load_s, terrain_setup.bvh_s);
  if (renderer && n > 0 && static_cast<size_t>(n) < sizeof buf) {
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), "; camera %s %dx%d, radiance map %.2f s",
                  renderer->name(), config.camera.size, config.camera.size, render_setup.radiance_map_s);
    if (suns.size() > 1 && n > 0 && static_cast<size_t>(n) < sizeof buf) {
      const size_t used = std::strlen(buf);
      std::snprintf(buf + used, sizeof buf - used, " (%zu suns of the envelope)", suns.size());
    }
  }
  return buf;
}

std::string terrain_key(const Config& config) {
  Config k;
  k.terrain = config.terrain;
  k.target = config.target;
  k.initial = config.initial;
  k.camera.focal_mm = config.camera.focal_mm;
  k.camera.sensor_mm = config.camera.sensor_mm;
  return to_toml(k);
}

std::string view_key(const Config& config) {
  Config k;
  k.camera = config.camera;
  // The grid's values, not the envelope fields it reads: sun_grid() is the one place for them.
  const SunGrid g = sun_grid(config.camera, config.envelope);
  char grid[160];
  std::snprintf(grid, sizeof grid, "suns %.17g %.17g %d x %.17g %.17g %d", g.el_lo, g.el_hi, g.el_steps, g.az_lo,
                g.az_hi, g.az_steps);
  return terrain_key(config) + "\n" + to_toml(k) + grid;
}

std::shared_ptr<const World> make_world(const Config& config, std::shared_ptr<const Terrain> terrain) {
  auto w = std::make_shared<World>();
  w->config = config;
  if (terrain) {
    w->terrain = std::move(terrain);
    w->terrain_setup.description = "(the same terrain as the world before)";
  } else {
    w->terrain = make_terrain(config, &w->terrain_setup);
  }
  if (config.camera.enabled) {
    w->renderer = make_renderer(config.camera.renderer, w->terrain, config.camera, &w->render_setup);
    const SunGrid grid = sun_grid(config.camera, config.envelope);
    for (int i = 0; i < grid.el_steps; ++i) {
      for (int j = 0; j < grid.az_steps; ++j) {
        SunNode node{grid.elevation(i), grid.azimuth(j), nullptr};
        if (grid.size() == 1) {
          node.renderer = w->renderer;
        } else {
          CameraParams cp = config.camera;
          cp.sun_elevation_deg = node.elevation_deg;
          cp.sun_azimuth_deg = node.azimuth_deg;
          RenderSetup rs;
          node.renderer = make_renderer(cp.renderer, w->terrain, cp, &rs);
          w->render_setup.radiance_map_s += rs.radiance_map_s;
        }
        w->suns.push_back(std::move(node));
      }
    }
  }
  return w;
}

EnvironmentFactory environment_factory(std::shared_ptr<const World> world, SensorWrapper wrap) {
  return [world, wrap]() {
    auto add = [&wrap](std::vector<std::unique_ptr<Sensor>>& v, std::unique_ptr<Sensor> s) {
      v.push_back(wrap ? wrap(std::move(s)) : std::move(s));
    };
    std::vector<std::unique_ptr<Sensor>> sensors;
    add(sensors, std::make_unique<RadarAltimeter>(world->config.altimeter, world->config.envelope));
    if (world->renderer)
      add(sensors, std::make_unique<CameraSensor>(world->suns, world->config.camera, world->config.envelope));
    return std::make_unique<Environment>(world->config, world->terrain, std::move(sensors));
  };
}

}  // namespace pinpoint

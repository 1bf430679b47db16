// The configured world, built once per run and shared read-only by every thread: the
// terrain (procedural or a DTM, with its Embree scene) and the camera's renderer. Each
// environment made from it gets its own sensors (radar altimeter against the terrain,
// and the camera when enabled). The one place where sim/ assembles its parts; tools/
// and ground/ both build their environments here.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/camera/camera_sensor.hpp"
#include "sim/camera/renderer.hpp"
#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/terrain/terrain.hpp"

namespace pinpoint {

struct World {
  Config config;
  std::shared_ptr<const Terrain> terrain;
  std::shared_ptr<const Renderer> renderer;  // null when the camera is disabled; the nominal sun
  // The suns of the operating envelope (sun_grid(): one node, `renderer`, when the sun is
  // fixed); every camera of the world draws its episode's sun from these.
  std::vector<SunNode> suns;
  TerrainSetup terrain_setup;
  RenderSetup render_setup;
  // "terrain: ...; 0.9 s + BVH 0.8 s; camera fast 16x16, radiance map 3.9 s"
  std::string describe() const;
};

// terrain: reuse this one (it must be make_terrain(c) of a configuration with the same
// terrain_key()); null: build it.
std::shared_ptr<const World> make_world(const Config& config, std::shared_ptr<const Terrain> terrain = nullptr);
// What the terrain depends on (its table, the target height, the camera's field and the
// initial-condition box that size it), as text: equal keys, equal terrains.
std::string terrain_key(const Config& config);
// What the renderers depend on (the terrain, the camera table and the suns of the envelope's
// sun_grid()), as text: worlds with equal keys see the same frames.
std::string view_key(const Config& config);

// Wraps each sensor an environment gets (e.g. to time it); identity when empty.
using SensorWrapper = std::function<std::unique_ptr<Sensor>(std::unique_ptr<Sensor>)>;

// Environments over the world: altimeter (+ camera) sensors, the terrain as the surface.
EnvironmentFactory environment_factory(std::shared_ptr<const World> world, SensorWrapper wrap = {});

}  // namespace pinpoint

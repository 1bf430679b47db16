// app/world_cache.hpp - the worlds of a run, built once per configuration and shared by
// everyone the run's owner hands the cache to (the environments of its threads, a
// guidance that navigates on the terrain, the cells of a sweep). An object its owner
// keeps, not a process-wide global: two runs in one process (tests, the Python module's
// objects) share only what they share a cache for.
#pragma once
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "sim/config.hpp"
#include "sim/world.hpp"

namespace pinpoint {

class WorldCache {
 public:
  // The world of `config` while anyone holds it, else a new one. A world of another
  // camera or sun over the same ground (a sweep's cells) reuses the terrain of a world
  // still held; one that differs only outside the camera and the sun grid (another
  // altimeter: two training envelopes as validation worlds) also reuses its renderers
  // and radiance maps. Thread-safe.
  std::shared_ptr<const World> world(const Config& config);

 private:
  std::mutex mutex_;
  std::map<std::string, std::weak_ptr<const World>> worlds_;      // by the whole configuration
  std::map<std::string, std::weak_ptr<const Terrain>> terrains_;  // by its terrain's keys
  std::map<std::string, std::weak_ptr<const World>> views_;       // by ground, camera and sun grid
};

}  // namespace pinpoint

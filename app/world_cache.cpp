#include "app/world_cache.hpp"

namespace pinpoint {

std::shared_ptr<const World> WorldCache::world(const Config& config) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::weak_ptr<const World>& slot = worlds_[to_toml(config)];
  std::shared_ptr<const World> w = slot.lock();
  if (!w) {
    std::weak_ptr<const Terrain>& ground = terrains_[terrain_key(config)];
    w = make_world(config, ground.lock());
    slot = w;
    ground = w->terrain;
  }
  return w;
}

}  // namespace pinpoint

#include "app/world_cache.hpp"

namespace pinpoint {

namespace {
// A world of `config` over the renderers of `view`, a world with the same view_key: the
// radiance maps (one per sun of the envelope) are built once.
std::shared_ptr<const World> world_over(const Config& config, const World& view) {
  auto w = std::make_shared<World>(view);
  w->config = config;
  w->terrain_setup = TerrainSetup{};  // nothing built for this one
  w->terrain_setup.description = "(the same terrain as the world before)";
  w->render_setup.radiance_map_s = 0.0;
  return w;
}
}  // namespace

std::shared_ptr<const World> WorldCache::world(const Config& config) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::weak_ptr<const World>& slot = worlds_[to_toml(config)];
  std::shared_ptr<const World> w = slot.lock();
  if (!w) {
    std::weak_ptr<const World>& view = views_[view_key(config)];
    std::weak_ptr<const Terrain>& ground = terrains_[terrain_key(config)];
    const std::shared_ptr<const World> same_view = view.lock();
    w = same_view ? world_over(config, *same_view) : make_world(config, ground.lock());
    slot = w;
    ground = w->terrain;
    view = w;  // the newest holder of these renderers
  }
  return w;
}

}  // namespace pinpoint

// Camera speed on the default terrain, single thread: fast path 16x16 and 64x64, the
// reference path 16x16, a whole environment step with the camera, and the one-off
// set-up (terrain generation, BVH build, radiance map) reported separately.
// Frames are rendered along a real ZEM/ZEV descent (positions cycle through it), so
// the caches see a moving footprint as in training, not one frame rendered again.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>

#include "sim/altimeter.hpp"
#include "sim/camera/camera_sensor.hpp"
#include "sim/camera/renderer.hpp"
#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/zemzev.hpp"

using namespace pinpoint;

namespace {
struct World {
  Config config;
  std::shared_ptr<const Terrain> terrain;
  std::shared_ptr<const Renderer> fast, reference;
  std::vector<Vec3> path;
  TerrainSetup setup;
  RenderSetup render_setup;
};
const World& world() {
  static const World w = [] {
    World x;
    x.terrain = make_terrain(x.config, &x.setup);
    x.fast = make_renderer("fast", x.terrain, x.config.camera, &x.render_setup, 1);
    x.reference = make_renderer("reference", x.terrain, x.config.camera);
    Environment env(x.config, flat_surface(x.config), default_sensors(x.config));
    ZemZevGuidance g(zemzev_params(x.config));
    std::vector<TrajectoryRow> rows;
    fly_episode(env, g, sample_scenarios(x.config, 1, 1)[0], 1, &rows);
    for (const auto& r : rows) x.path.push_back(r.r_m);
    std::fprintf(stderr, "set-up: %s\n  generation %.3f s, BVH %.3f s, radiance map (1 thread) %.3f s\n", x.setup.description.c_str(),
                 x.setup.load_s, x.setup.bvh_s, x.render_setup.radiance_map_s);
    return x;
  }();
  return w;
}

void render_path(benchmark::State& st, const Renderer& r, int size) {
  const World& w = world();
  const PinholeCamera cam{size, w.config.camera.focal_mm, w.config.camera.sensor_mm};
  RenderScratch scratch;
  std::vector<float> px(static_cast<size_t>(size) * size);
  size_t k = 0;
  for (auto _ : st) {
    r.render(w.path[k++ % w.path.size()], cam, scratch, px.data());
    benchmark::DoNotOptimize(px.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}
}  // namespace

static void BM_SetupDefaultTerrain(benchmark::State& st) {
  for (auto _ : st) {
    const Config c;
    TerrainSetup ts;
    RenderSetup rs;
    auto t = make_terrain(c, &ts);
    auto r = make_renderer("fast", t, c.camera, &rs, 1);
    st.counters["generate_s"] = ts.load_s;
    st.counters["bvh_s"] = ts.bvh_s;
    st.counters["radiance_map_s"] = rs.radiance_map_s;
    benchmark::DoNotOptimize(r.get());
  }
}
BENCHMARK(BM_SetupDefaultTerrain)->Unit(benchmark::kSecond)->Iterations(1);

static void BM_Fast16(benchmark::State& st) { render_path(st, *world().fast, 16); }
BENCHMARK(BM_Fast16)->Unit(benchmark::kMicrosecond);
static void BM_Fast64(benchmark::State& st) { render_path(st, *world().fast, 64); }
BENCHMARK(BM_Fast64)->Unit(benchmark::kMicrosecond);
static void BM_Fast256(benchmark::State& st) { render_path(st, *world().fast, 256); }
BENCHMARK(BM_Fast256)->Unit(benchmark::kMicrosecond);
static void BM_Reference16(benchmark::State& st) { render_path(st, *world().reference, 16); }
BENCHMARK(BM_Reference16)->Unit(benchmark::kMillisecond);

static void BM_EnvironmentStepWithCamera(benchmark::State& st) {
  const World& w = world();
  std::vector<std::unique_ptr<Sensor>> s;
  s.push_back(std::make_unique<RadarAltimeter>(w.config.altimeter));
  s.push_back(std::make_unique<CameraSensor>(w.fast, w.config.camera));
  Environment env(w.config, w.terrain, std::move(s));
  ZemZevGuidance g(zemzev_params(w.config));
  const auto scenarios = sample_scenarios(w.config, 1, 16);
  size_t i = 0;
  env.reset(scenarios[0], 1);
  for (auto _ : st) {
    if (env.done()) env.reset(scenarios[++i % scenarios.size()], 1);
    benchmark::DoNotOptimize(env.step(g.command_n(env.observation())).reward);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_EnvironmentStepWithCamera)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

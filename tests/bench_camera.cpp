// Camera speed on the default terrain, single thread: fast path 16x16 (one descent, and
// eight interleaved), 64x64 and 256x256, the
// reference path 16x16, a whole environment step with the camera, and the one-off
// set-up (terrain generation, BVH build, radiance map) reported separately.
// Frames are rendered along a real ZEM/ZEV descent (positions cycle through it), so
// the caches see a moving footprint as in training, not one frame rendered again.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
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
  std::vector<Vec3> interleaved;  // 8 descents, one step of each in turn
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
    std::vector<std::vector<Vec3>> paths;
    for (const Scenario& s : sample_scenarios(x.config, 2, 8)) {
      rows.clear();
      fly_episode(env, g, s, 1, &rows);
      paths.emplace_back();
      for (const auto& r : rows) paths.back().push_back(r.r_m);
    }
    for (size_t k = 0; k < x.path.size(); ++k)
      for (const auto& p : paths) x.interleaved.push_back(p[k % p.size()]);
    std::fprintf(stderr, "set-up: %s\n  generation %.3f s, BVH %.3f s, radiance map (1 thread) %.3f s\n",
                 x.setup.description.c_str(), x.setup.load_s, x.setup.bvh_s, x.render_setup.radiance_map_s);
    return x;
  }();
  return w;
}

void render_path(benchmark::State& st, const Renderer& r, int size, bool interleaved = false) {
  const World& w = world();
  const std::vector<Vec3>& path = interleaved ? w.interleaved : w.path;
  const PinholeCamera cam{size, w.config.camera.focal_mm, w.config.camera.sensor_mm};
  RenderScratch scratch;
  std::vector<float> px(static_cast<size_t>(size) * size);
  size_t k = 0;
  for (auto _ : st) {
    r.render(path[k++ % path.size()], cam, scratch, px.data());
    benchmark::DoNotOptimize(px.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}
}  // namespace

double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall times (the machine may be shared), plus the CPU time of the one-thread radiance
// map (it runs on the calling thread only) and the wall time of a two-thread build.
static void BM_SetupDefaultTerrain(benchmark::State& st) {
  for (auto _ : st) {
    const Config c;
    TerrainSetup ts;
    RenderSetup rs, rs2;
    auto t = make_terrain(c, &ts);
    const double cpu0 = thread_cpu_s();
    auto r = make_renderer("fast", t, c.camera, &rs, 1);
    const double cpu1 = thread_cpu_s();
    auto r2 = make_renderer("fast", t, c.camera, &rs2, 2);
    st.counters["generate_s"] = ts.load_s;
    st.counters["bvh_s"] = ts.bvh_s;
    st.counters["radiance_map_s"] = rs.radiance_map_s;
    st.counters["radiance_map_cpu_s"] = cpu1 - cpu0;
    st.counters["radiance_map_2threads_s"] = rs2.radiance_map_s;
    benchmark::DoNotOptimize(r.get());
    benchmark::DoNotOptimize(r2.get());
  }
}
BENCHMARK(BM_SetupDefaultTerrain)->Unit(benchmark::kSecond)->Iterations(1);

static void BM_Fast16(benchmark::State& st) { render_path(st, *world().fast, 16); }
BENCHMARK(BM_Fast16)->Unit(benchmark::kMicrosecond);
// Eight descents in turn (training steps many environments per thread): the caches
// do not see the previous frame's footprint.
static void BM_Fast16Interleaved(benchmark::State& st) { render_path(st, *world().fast, 16, true); }
BENCHMARK(BM_Fast16Interleaved)->Unit(benchmark::kMicrosecond);
static void BM_Fast64(benchmark::State& st) { render_path(st, *world().fast, 64); }
BENCHMARK(BM_Fast64)->Unit(benchmark::kMicrosecond);
static void BM_Fast256(benchmark::State& st) { render_path(st, *world().fast, 256); }
BENCHMARK(BM_Fast256)->Unit(benchmark::kMicrosecond);
static void BM_Reference16(benchmark::State& st) { render_path(st, *world().reference, 16); }
BENCHMARK(BM_Reference16)->Unit(benchmark::kMillisecond);

// Environment steps flown by ZEM/ZEV over 16 scenarios in turn, with the altimeter and,
// when `camera`, the fast 16 x 16 camera.
void step_environment(benchmark::State& st, bool camera) {
  const World& w = world();
  std::vector<std::unique_ptr<Sensor>> s;
  s.push_back(std::make_unique<RadarAltimeter>(w.config.altimeter));
  if (camera) s.push_back(std::make_unique<CameraSensor>(w.fast, w.config.camera));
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

static void BM_EnvironmentStepWithCamera(benchmark::State& st) { step_environment(st, true); }
BENCHMARK(BM_EnvironmentStepWithCamera)->Unit(benchmark::kMicrosecond);
// The same on 1 and 2 threads, each with its own environment over the one shared world
// (as the collector's workers and VecEnv's pool): items_per_second is the total rate,
// so 2 against 1 is the scaling of the environment step itself.
BENCHMARK(BM_EnvironmentStepWithCamera)
    ->Name("BM_EnvironmentStepWithCameraThreads")
    ->Unit(benchmark::kMicrosecond)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime();
static void BM_Fast16InterleavedThreads(benchmark::State& st) { render_path(st, *world().fast, 16, true); }
BENCHMARK(BM_Fast16InterleavedThreads)->Unit(benchmark::kMicrosecond)->Threads(1)->Threads(2)->UseRealTime();
static void BM_EnvironmentStepNoCameraThreads(benchmark::State& st) { step_environment(st, false); }
BENCHMARK(BM_EnvironmentStepNoCameraThreads)->Unit(benchmark::kMicrosecond)->Threads(1)->Threads(2)->UseRealTime();

// The fast path without the SAT pyramid (exact level 0 only), for comparison.
static void BM_Fast16Level0(benchmark::State& st) {
  const auto& fast = dynamic_cast<const FastRenderer&>(*world().fast);
  const FastRenderer level0(std::shared_ptr<const RadianceMap>(world().fast, &fast.map()), 1e9);
  render_path(st, level0, 16);
}
BENCHMARK(BM_Fast16Level0)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

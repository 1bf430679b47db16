// Terrain-relative navigation per frame, one thread, default terrain: localisation of a
// frame (warp, NCC over the predicted window, sub-pixel peak, covariance) plus the filter
// step (propagation, altimeter and fix updates), at 16, 64 and 256 px. Frames are
// rendered beforehand along a ZEM/ZEV descent (every 4th step; rendering is not timed);
// each iteration starts the filter converged at the true state (5 m, 0.5 m/s) of its frame.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>

#include "nav/localiser.hpp"
#include "nav/nav_filter.hpp"
#include "nav/trn_guidance.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/world.hpp"
#include "sim/zemzev.hpp"

using namespace pinpoint;

namespace {
struct Sample {
  Observation obs;
  Vec3 cmd;
};
struct Bench {
  std::shared_ptr<const World> world;
  std::shared_ptr<const nav::ReferenceMap> map;
  std::vector<std::vector<Sample>> by_size;  // 16, 64, 256
};
const Bench& bench() {
  static const Bench b = [] {
    Bench x;
    Config c;
    c.camera.size = 16;
    x.world = make_world(c);
    const auto t0 = std::chrono::steady_clock::now();
    x.map = nav::reference_map_for(*x.world);
    std::fprintf(stderr, "reference map: %d levels, %.1f MB, %.2f s\n", x.map->levels(), x.map->bytes() / 1e6,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (const int n : {16, 64, 256}) {
      auto w = std::make_shared<World>(*x.world);
      w->config.camera.size = n;
      auto env = environment_factory(w)();
      ZemZevGuidance g(zemzev_params(c));
      const Observation* obs = &env->reset(sample_scenarios(c, 1, 1)[0], 1);
      std::vector<Sample> s;
      for (int k = 0; !env->done(); ++k) {
        const Vec3 cmd = g.command_n(*obs);
        if (k % 4 == 0) s.push_back({*obs, cmd});
        obs = &env->step(cmd).obs;
      }
      x.by_size.push_back(std::move(s));
    }
    return x;
  }();
  return b;
}

void localise_and_update(benchmark::State& st, int which) {
  const Bench& b = bench();
  const std::vector<Sample>& samples = b.by_size[static_cast<size_t>(which)];
  const Config& c = b.world->config;
  nav::Localiser loc(b.map, PinholeCamera{samples[0].obs.camera.size, c.camera.focal_mm, c.camera.sensor_mm}, c.nav);
  nav::NavFilter f(nav::NavFilterParams::from(c));
  nav::Mat6 P0 = nav::Mat6::Zero();
  P0.diagonal() << 25, 25, 25, 0.25, 0.25, 0.25;
  size_t k = 0, fixes = 0, n = 0;
  for (auto _ : st) {
    const Sample& s = samples[k];
    k = (k + 1) % samples.size();
    nav::Vec6 x;
    x << s.obs.truth.r_m, s.obs.truth.v_mps;
    f.reset(x, P0, s.obs.truth.m_kg);
    f.propagate(s.cmd, 0.2);
    nav::Vec6 hz = nav::Vec6::Zero(), hv = nav::Vec6::Zero();
    hz(2) = 1.0;
    hv(5) = 1.0;
    const double g = b.map->ground_z_m(f.r_m().x(), f.r_m().y());
    f.update_scalar(hz, g + s.obs.altimeter.altitude_m, 1.0);
    f.update_scalar(hv, s.obs.altimeter.vz_mps, 0.01);
    const nav::Fix fix = loc.locate(s.obs.camera, f.r_m().head<2>(), f.P().topLeftCorner<2, 2>(), f.r_m().z());
    if (fix.valid) fixes += f.update_position_xy(fix.xy_m, fix.cov_m2) ? 1 : 0;
    ++n;
    benchmark::DoNotOptimize(f.x());
  }
  st.counters["fixes_accepted"] = n ? static_cast<double>(fixes) / static_cast<double>(n) : 0.0;
}
}  // namespace

static void BM_LocaliseAndUpdate16(benchmark::State& st) { localise_and_update(st, 0); }
static void BM_LocaliseAndUpdate64(benchmark::State& st) { localise_and_update(st, 1); }
static void BM_LocaliseAndUpdate256(benchmark::State& st) { localise_and_update(st, 2); }
BENCHMARK(BM_LocaliseAndUpdate16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocaliseAndUpdate64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocaliseAndUpdate256)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();

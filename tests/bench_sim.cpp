// Simulator speed (no rendering): environment steps per second and whole ZEM/ZEV episodes.
#include <benchmark/benchmark.h>

#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/zemzev.hpp"

using namespace pinpoint;

static void BM_EnvironmentStep(benchmark::State& st) {
  const Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const auto scenarios = sample_scenarios(c, 1, 1);
  env.reset(scenarios[0], 1);
  const Vec3 hover(0, 0, 1500 * 1.62);
  for (auto _ : st) {
    if (env.done()) env.reset(scenarios[0], 1);
    benchmark::DoNotOptimize(env.step(hover).reward);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_EnvironmentStep);

static void BM_ZemZevCommand(benchmark::State& st) {
  const Config c;
  ZemZevGuidance g(zemzev_params(c));
  Observation o;
  o.truth = {Vec3(1800, 50, 2300), Vec3(-90, 5, -25), 1500, Vec3(0, 0, -1.62)};
  for (auto _ : st) benchmark::DoNotOptimize(g.command_n(o));
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ZemZevCommand);

static void BM_ZemZevEpisode(benchmark::State& st) {
  const Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  ZemZevGuidance g(zemzev_params(c));
  const auto scenarios = sample_scenarios(c, 1, 64);
  size_t i = 0;
  int64_t steps = 0;
  for (auto _ : st) {
    const EpisodeRecord r = fly_episode(env, g, scenarios[i++ % scenarios.size()], 1);
    steps += r.steps;
    benchmark::DoNotOptimize(r.pos_err_m);
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["steps_per_episode"] =
      benchmark::Counter(static_cast<double>(steps) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_ZemZevEpisode)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

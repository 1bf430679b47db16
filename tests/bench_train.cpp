// Benchmarks of the training toolchain (ground/train): environment steps per second in
// rollouts (state mode on flat ground; image mode with the camera when the library is
// there), time per PPO update at the default size (10 episodes, 60-step windows), and
// the measured share of rollout time in rendering (sensor measure) and inference.
#include <benchmark/benchmark.h>

#include <memory>

#include "ground/train/collector.hpp"
#include "ground/train/env_factory.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {

const EnvironmentFactory& camera_factory() {
  static const EnvironmentFactory f = training_environment_factory(Config{}, Mode::kImage);
  return f;
}

void rollout(benchmark::State& st, Mode mode, bool camera) {
  Config world;
  if (!camera) world.camera.enabled = false;
  TrainConfig tc;
  tc.mode = mode;
  Agent agent(tc, 1);
  Collector col(world, camera ? camera_factory() : flat_environment_factory(world), mode, 1);
  long steps = 0;
  double render = 0, infer = 0, wall = 0;
  std::int64_t first = 0;
  for (auto _ : st) {
    const Collection c = col.collect(agent, 1, 0x62656e63ULL, first, 2);
    first += 2;
    steps += c.steps();
    render += c.timing.render_s;
    infer += c.timing.inference_s;
    wall += c.timing.wall_s;
  }
  st.counters["steps/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  st.counters["render_share"] = render / wall;
  st.counters["inference_share"] = infer / wall;
}

void BM_RolloutState(benchmark::State& st) { rollout(st, Mode::kState, false); }
void BM_RolloutImageNoCamera(benchmark::State& st) { rollout(st, Mode::kImage, false); }
void BM_RolloutImageCamera(benchmark::State& st) { rollout(st, Mode::kImage, true); }

void ppo_update(benchmark::State& st, Mode mode) {
  Config world;
  world.camera.enabled = false;
  TrainConfig tc;
  tc.mode = mode;
  Agent agent(tc, 1);
  Collector col(world, flat_environment_factory(world), mode, 1);
  const Collection c = col.collect(agent, 1, 0x62656e63ULL, 0, tc.episodes_per_update);
  std::int64_t u = 0;
  for (auto _ : st) {
    ppo::RolloutStorage r = c.storage;
    benchmark::DoNotOptimize(agent.update(r, u++));
  }
  st.counters["steps"] = static_cast<double>(c.steps());
}
void BM_PpoUpdateImage(benchmark::State& st) { ppo_update(st, Mode::kImage); }
void BM_PpoUpdateState(benchmark::State& st) { ppo_update(st, Mode::kState); }

}  // namespace

BENCHMARK(BM_RolloutState)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_RolloutImageNoCamera)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_RolloutImageCamera)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PpoUpdateImage)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PpoUpdateState)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();

// Host time per guidance step (executive + network), float32 and fixed point, on the
// committed weights. Run: build/<preset>/bench/bench_flight
#include <benchmark/benchmark.h>

#include <memory>

#include "flight_reference.hpp"
#include "pinpoint/flight/executive.hpp"
#include "generated/random_seed1.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace gen = pinpoint::flight::generated::random_seed1;

template <class A>
void bench_step(benchmark::State& state, const typename A::Blob& w) {
  auto g = std::make_unique<fl::FlightGuidance<A>>();
  auto frame = std::make_unique<fl::FlightCameraFrame>();
  flight_test::Rng rng(1);
  flight_test::random_image(rng, frame->pixels);
  if (fl::init(*g, fl::FlightConfig{}, w) != fl::InitStatus::kOk) {
    state.SkipWithError("init failed");
    return;
  }
  fl::TimeUs t = 0;
  for (auto _ : state) {
    frame->t_us = t - 1000;
    const fl::StepOutput o = fl::step(*g, frame.get(), {2000.0f, -20.0f, true}, t);
    benchmark::DoNotOptimize(o);
    t += 200000;
  }
}

void BM_StepF32(benchmark::State& s) { bench_step<fl::ArithF32>(s, gen::kWeightsF32); }
void BM_StepQ15(benchmark::State& s) { bench_step<fl::ArithQ15>(s, gen::kWeightsQ15); }
BENCHMARK(BM_StepF32);
BENCHMARK(BM_StepQ15);

}  // namespace

BENCHMARK_MAIN();

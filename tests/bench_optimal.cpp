// Fuel-optimal solve of one scenario (free final time: the tf search and the final solve
// with 100 intervals), and one receding-horizon re-plan of the adaptive guidance (fixed
// final time, 1 s intervals).
#include <benchmark/benchmark.h>

#include "sim/optimal/fuel_optimal.hpp"

using namespace pinpoint;

namespace {
DescentProblem problem(bool failure) {
  DescentProblem p;
  p.r0_m = Vec3(1750, 100, 2350);
  p.v0_mps = Vec3(-90, -10, -25);
  if (failure) p.axis_cap_n[2] = 0.6 * p.tmax_n;
  return p;
}

void BM_SolveFreeFinalTime(benchmark::State& state) {
  const DescentProblem p = problem(state.range(0) != 0);
  int solves = 0;
  for (auto _ : state) {
    const OptimalTrajectory t = solve_fuel_optimal(p);
    if (!t.ok()) state.SkipWithError(t.message.c_str());
    solves = t.solves;
    benchmark::DoNotOptimize(t.fuel_kg);
  }
  state.counters["lp_solves"] = solves;
}
BENCHMARK(BM_SolveFreeFinalTime)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ReplanFixedTime(benchmark::State& state) {
  const DescentProblem p = problem(true);
  const OptimalTrajectory t0 = solve_fuel_optimal(p);
  const int n = static_cast<int>(std::ceil(t0.tf_s));
  for (auto _ : state) {
    const OptimalTrajectory t = solve_fixed_time(p, t0.tf_s, n);
    if (!t.ok()) state.SkipWithError(t.message.c_str());
    benchmark::DoNotOptimize(t.fuel_kg);
  }
}
BENCHMARK(BM_ReplanFixedTime)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();

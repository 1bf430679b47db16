// The trainer's GEMM shapes (one minibatch of 17 windows x 60 steps) through Eigen, as
// ground/nn computes them, and through libxsmm's JIT kernels, side by side in one run:
// the measurement behind keeping Eigen (docs/results.md, "Speed of training").
// Built only where libxsmm is installed (libxsmm-dev; not a dependency of the project).
#include <benchmark/benchmark.h>
#include <libxsmm.h>

#include "ground/nn/gemm.hpp"

namespace {

using M = Eigen::MatrixXf;

struct Shape {
  int m, n, k, calls;  // C (m x n) = A (m x k) B (k x n), `calls` times per minibatch
};
// W_hh h per step, W_ih x over all steps, W_hh^T dgh per step, W_ih^T dgi, fc1.
constexpr Shape kShapes[] = {
    {219, 17, 73, 60}, {219, 1020, 144, 1}, {73, 17, 219, 60}, {144, 1020, 219, 1}, {30, 1020, 73, 1}};

void BM_GemmEigen(benchmark::State& state) {
  const Shape s = kShapes[state.range(0)];
  const M A = M::Random(s.m, s.k), B = M::Random(s.k, s.n);
  M C(s.m, s.n);
  for (auto _ : state) {
    for (int i = 0; i < s.calls; ++i) pinpoint::nn::gemm(A, B, C, false);
    benchmark::DoNotOptimize(C.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(
      2.0 * s.m * s.n * s.k * s.calls, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}

void BM_GemmLibxsmm(benchmark::State& state) {
  const Shape s = kShapes[state.range(0)];
  const M A = M::Random(s.m, s.k), B = M::Random(s.k, s.n);
  M C(s.m, s.n), Ce(s.m, s.n);
  const float alpha = 1.0f, beta = 0.0f;
  const int flags = LIBXSMM_GEMM_FLAG_NONE, prefetch = LIBXSMM_PREFETCH_NONE;
  const libxsmm_smmfunction kernel =
      libxsmm_smmdispatch(s.m, s.n, s.k, nullptr, nullptr, nullptr, &alpha, &beta, &flags, &prefetch);
  if (kernel == nullptr) {
    state.SkipWithError("libxsmm has no JIT kernel for this shape on this CPU");
    return;
  }
  kernel(A.data(), B.data(), C.data());
  pinpoint::nn::gemm(A, B, Ce, false);
  if ((C - Ce).cwiseAbs().maxCoeff() > 1e-3f) {
    state.SkipWithError("libxsmm and Eigen disagree");
    return;
  }
  for (auto _ : state) {
    for (int i = 0; i < s.calls; ++i) kernel(A.data(), B.data(), C.data());
    benchmark::DoNotOptimize(C.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(
      2.0 * s.m * s.n * s.k * s.calls, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}

BENCHMARK(BM_GemmEigen)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GemmLibxsmm)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  libxsmm_init();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  libxsmm_finalize();
  return 0;
}

// Trainer network speed: policy (CNN-GRU) and critic forward + backward over a batch of
// B 60-step windows (time-major, 16 x 16 images), and the rollout-time single step.
#include <benchmark/benchmark.h>

#include "ground/nn/init.hpp"
#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;

namespace {

void fill(Mat<float>& m, Rng& rng, double s) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(s * rng.normal());
}

struct Setup {
  int T, B;
  PolicyNet<float> net;
  Mlp<float> critic{{5, 60, 17, 5, 1}, "critic"};
  ParamList<float> ps;
  Mat<float> img, vec, h0, keep, G, cin, cg, dh0;
  Setup(int T_, int B_) : T(T_), B(B_) {
    Rng rng(1);
    init_policy(net, rng);
    init_mlp(critic, rng, 1.4142135623730951, 1.0);
    net.collect(ps);
    critic.collect(ps);
    img.resize(PolicyNet<float>::kPixels, T * B);
    vec.resize(2, T * B);
    h0.resize(73, B);
    G.resize(3, T * B);
    cin.resize(5, T * B);
    cg.resize(1, T * B);
    fill(img, rng, 1.0);
    fill(vec, rng, 1.0);
    fill(h0, rng, 0.3);
    fill(G, rng, 1.0);
    fill(cin, rng, 1.0);
    fill(cg, rng, 1.0);
    keep = Mat<float>::Ones(T, B);
    pass();  // sizes every work buffer (allocation and first-touch page faults untimed)
  }
  void pass() {
    zero_grads(ps);
    net.forward(img, vec, h0, keep, T, B);
    net.backward(vec, G, &dh0);
    critic.forward(cin);
    critic.backward(cin, cg, nullptr);
  }
};

void BM_PolicyCriticFwdBwdWindows(benchmark::State& state) {
  Setup s(60, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    s.pass();
    benchmark::DoNotOptimize(s.ps.front().grad[0]);
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * s.T * s.B, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PolicyCriticFwdBwdWindows)->Arg(8)->Arg(17)->Arg(67)->Unit(benchmark::kMillisecond);

void BM_PolicyForwardWindows(benchmark::State& state) {
  Setup s(60, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.net.forward(s.img, s.vec, s.h0, s.keep, s.T, s.B).data());
  }
}
BENCHMARK(BM_PolicyForwardWindows)->Arg(17)->Unit(benchmark::kMillisecond);

void BM_PolicyRolloutStep(benchmark::State& state) {
  // One guidance step for B environments (T = 1), as during rollouts.
  Setup s(1, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.net.forward(s.img, s.vec, s.h0, s.keep, 1, s.B).data());
  }
}
BENCHMARK(BM_PolicyRolloutStep)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// The hot loops (policy and critic forward + backward over a batch of 60-step windows)
// allocate nothing once their buffers are sized: EIGEN_RUNTIME_NO_MALLOC with
// eigen_assert live in this release build. The network code is header-only templates,
// instantiated here under these macros (this test links no other Eigen-using object).
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cmath>
#include <cstdio>
namespace {
std::atomic<int> g_eigen_failures{0};
}
[[gnu::noinline]] void pinpoint_eigen_assert_failed(const char* what) {
  ++g_eigen_failures;
  std::fprintf(stderr, "eigen_assert failed: %s\n", what);
}
#define eigen_assert(x)                         \
  do {                                          \
    if (!(x)) pinpoint_eigen_assert_failed(#x); \
  } while (0)

#include <gtest/gtest.h>

#include "ground/nn/init.hpp"
#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "ground/ppo/ppo_loss.hpp"
#include "nn_gradcheck.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;
using namespace pinpoint::nn::test;

TEST(NnNoMalloc, DisallowedAllocationIsCaught) {
  g_eigen_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    Mat<float> m(64, 64);  // must be reported
    m.setZero();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GE(g_eigen_failures.load(), 1);
  g_eigen_failures = 0;
}

TEST(NnNoMalloc, PolicyAndCriticForwardBackwardDoNotAllocate) {
  const int T = 60, B = 8;
  Rng rng(1);
  PolicyNet<float> net;
  init_policy(net, rng);
  Mlp<float> critic({5, 60, 17, 5, 1}, "critic");
  init_mlp(critic, rng, 1.4142135623730951, 1.0);
  ParamList<float> ps;
  net.collect(ps);
  critic.collect(ps);
  Mat<float> img(PolicyNet<float>::kPixels, T * B), vec(2, T * B), h0(73, B), G(3, T * B);
  Mat<float> cin(5, T * B), cg(1, T * B), dh0(73, B);
  Mat<float> keep = Mat<float>::Ones(T, B);
  fill_normal(img, rng, 1.0);
  fill_normal(vec, rng, 1.0);
  fill_normal(h0, rng, 0.3);
  fill_normal(G, rng, 1.0);
  fill_normal(cin, rng, 1.0);
  fill_normal(cg, rng, 1.0);
  keep(30, 2) = 0.0f;
  auto pass = [&] {
    zero_grads(ps);
    net.forward(img, vec, h0, keep, T, B);
    net.backward(vec, G, &dh0);
    critic.forward(cin);
    critic.backward(cin, cg, nullptr);
  };
  pass();  // sizes every buffer
  g_eigen_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  pass();
  pass();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_eigen_failures.load(), 0);
}

TEST(NnNoMalloc, PpoLossForwardBackwardDoesNotAllocate) {
  using namespace pinpoint::ppo;
  const int T = 60, B = 6;
  Rng rng(2);
  PolicyNet<float> net;
  init_policy(net, rng);
  DiagGaussian<float> head(3, -0.5);
  Mlp<float> critic({5, 60, 17, 5, 1}, "critic");
  init_mlp(critic, rng, 1.4142135623730951, 1.0);
  ParamList<float> ps;
  net.collect(ps);
  head.collect(ps);
  critic.collect(ps);
  WindowBatch<float> b;
  b.resize(T, B, 5);
  fill_normal(b.image, rng, 1.0);
  fill_normal(b.vec, rng, 1.0);
  fill_normal(b.critic, rng, 1.0);
  fill_normal(b.action, rng, 0.3);
  fill_normal(b.logp_old, rng, 0.5);
  fill_normal(b.adv, rng, 1.0);
  fill_normal(b.ret, rng, 1.0);
  fill_normal(b.h0, rng, 0.3);
  b.keep.setOnes();
  b.valid.setOnes();
  b.valid.rightCols(40).setZero();
  PpoLossWork<float> w;
  fill_normal(b.teacher, rng, 0.3);
  fill_normal(b.aux_target, rng, 0.3);
  Dense<float> aux{PolicyNet<float>::kHidden, kAuxTargets, Activation::kLinear, "aux"};
  aux.collect(ps);
  const LossCoefficients c{0.2, 0.5, 0.01, 1.0, 0.5, 0.5};
  zero_grads(ps);
  ppo_loss(net, head, critic, &aux, b, c, true, w);  // sizes every buffer
  g_eigen_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  zero_grads(ps);
  const LossStats st = ppo_loss(net, head, critic, &aux, b, c, true, w);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_eigen_failures.load(), 0);
  EXPECT_TRUE(std::isfinite(st.total));
}

// ground/train/state_policy: the state-mode policy's backward pass matches central
// finite differences in double (it trains through ppo::PpoUpdaterOf like the image one).
#include <gtest/gtest.h>

#include <cmath>

#include "ground/train/state_policy.hpp"
#include "nn_gradcheck.hpp"
#include "ppo_toy.hpp"

using namespace pinpoint;

TEST(StatePolicy, BackwardMatchesFiniteDifferences) {
  using S = double;
  train::StatePolicyNet<S> net(6);
  Rng rng(21);
  nn::ParamList<S> ps;
  net.collect(ps);
  nn::test::fill_params(ps, rng, 0.3);
  const int T = 5, B = 2;
  nn::Mat<S> x(train::kStateInputs + 3, T * B), vec = nn::Mat<S>::Zero(2, T * B), h0(net.kHidden, B),
      keep = nn::Mat<S>::Ones(T, B), w(3, T * B);
  nn::test::fill_normal(x, rng, 1.0);
  nn::test::fill_normal(h0, rng, 0.5);
  nn::test::fill_normal(w, rng, 1.0);
  keep(2, 1) = 0.0;  // an episode start inside the window
  auto loss = [&]() { return (net.forward(x, vec, h0, keep, T, B).array() * w.array()).sum(); };
  nn::zero_grads(ps);
  (void)loss();
  net.backward(vec, w, nullptr);
  for (const auto& p : ps) {
    const nn::test::CheckResult r = nn::test::check_tensor(p.value, p.grad, p.size, loss, 300);
    EXPECT_LT(r.max_rel, 1e-6) << p.name;
  }
}

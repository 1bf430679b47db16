// ground/train/state_policy: the state-mode policy's backward pass matches central
// finite differences in double (it trains through ppo::PpoUpdaterOf like the image one).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ground/train/agent.hpp"
#include "ground/train/export_policy.hpp"
#include "ground/train/state_policy.hpp"
#include "common/error.hpp"
#include "nn_gradcheck.hpp"
#include "ppo_toy.hpp"

using namespace pinpoint;

namespace {
void check_gradients(bool recurrent) {
  using S = double;
  train::StatePolicyNet<S> net(6, recurrent);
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
}  // namespace

TEST(StatePolicy, BackwardMatchesFiniteDifferences) { check_gradients(true); }
TEST(StatePolicy, FeedForwardAblationBackwardMatchesFiniteDifferences) { check_gradients(false); }

TEST(StatePolicy, FeedForwardAblationHasNoMemory) {
  train::StatePolicyNet<float> ff(8, false), gru(8, true);
  Rng rng(5);
  train::init_state_policy(ff, rng);
  train::init_state_policy(gru, rng);
  nn::ParamList<float> ps;
  ff.collect(ps);
  for (const auto& p : ps) EXPECT_NE(std::string(p.name).rfind("gru", 0), 0u) << p.name;  // no GRU weights train
  const int T = 4, B = 1;
  nn::Mat<float> x = nn::Mat<float>::Ones(train::kStateInputs, T * B), vec = nn::Mat<float>::Zero(2, T * B),
                 keep = nn::Mat<float>::Ones(T, B);
  const nn::Mat<float> h0a = nn::Mat<float>::Zero(ff.kHidden, B), h0b = nn::Mat<float>::Constant(ff.kHidden, B, 0.7f);
  const nn::Mat<float> a = ff.forward(x, vec, h0a, keep, T, B);
  EXPECT_EQ(a, ff.forward(x, vec, h0b, keep, T, B));          // h0 ignored
  for (int t = 1; t < T; ++t) EXPECT_EQ(a.col(t), a.col(0));  // same input, same output
  const nn::Mat<float> g = gru.forward(x, vec, h0a, keep, T, B);
  EXPECT_NE(g.col(0), g.col(T - 1));  // while the GRU carries its state along
}

TEST(StatePolicy, FeedForwardImageAblationHasNoFlightBlob) {
  train::TrainConfig tc;
  tc.recurrent = false;
  tc.mode = train::Mode::kState;
  EXPECT_NO_THROW(train::Agent(tc, 1));
  tc.mode = train::Mode::kImage;
  const train::Agent ff(tc, 1);
  EXPECT_FALSE(ff.image_policy.recurrent);
  EXPECT_THROW((void)train::agent_blob(ff), InputError);  // the flight module is the CNN-GRU
}

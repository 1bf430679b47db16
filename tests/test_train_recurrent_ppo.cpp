// ground/train/recurrent_ppo + state_policy: the policy-generic updater is the same
// algorithm as ppo::PpoUpdater (same bits with nn::PolicyNet), and the state policy's
// backward pass matches central finite differences in double.
#include <gtest/gtest.h>

#include <cmath>

#include "ground/train/recurrent_ppo.hpp"
#include "ground/train/state_policy.hpp"
#include "nn_gradcheck.hpp"
#include "ppo_toy.hpp"

using namespace pinpoint;

TEST(RecurrentPpo, SameBitsAsPpoUpdaterOnThePolicyNet) {
  ppo::PpoConfig c;
  c.window = 8;
  c.minibatches = 3;
  c.epochs = 3;
  ppo::test::Toy a(11), b(11);
  ppo::RolloutStorage ra(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden), rb = ra;
  Rng ga(3), gb(3);
  a.rollout(ra, 4, 20, ga);
  b.rollout(rb, 4, 20, gb);
  ppo::PpoUpdater ua(a.policy, a.head, a.critic, c, 77);
  train::PpoUpdaterOf<nn::PolicyNet<float>> ub(b.policy, b.head, b.critic, c, 77);
  for (int u = 0; u < 2; ++u) {
    const ppo::UpdateDiagnostics da = ua.update(ra);
    const ppo::UpdateDiagnostics db = ub.update(rb);
    EXPECT_EQ(da.kl, db.kl);
    EXPECT_EQ(da.value_loss, db.value_loss);
    EXPECT_EQ(da.clip_fraction, db.clip_fraction);
    EXPECT_EQ(da.next_clip, db.next_clip);
    EXPECT_EQ(da.minibatch_steps, db.minibatch_steps);
  }
  nn::Vec<float> pa, pb;
  nn::get_values(ua.params(), pa);
  nn::get_values(ub.params(), pb);
  ASSERT_EQ(pa.size(), pb.size());
  for (Eigen::Index i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << "parameter " << i;
}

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

// Rollout storage and the recurrent minibatch generator: 60-step windows that start
// from the stored hidden state, padding and masks, equal-width shuffled minibatches.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "ground/ppo/rollout.hpp"

using namespace pinpoint;
using namespace pinpoint::ppo;

namespace {

constexpr int kP = nn::PolicyNet<float>::kPixels;
constexpr int kH = nn::PolicyNet<float>::kHidden;

// Episode e, step t: every stored value encodes (e, t).
float code(int e, int t) { return static_cast<float>(1000 * (e + 1) + t); }

RolloutStorage make(const std::vector<int>& lengths) {
  RolloutStorage r(kP, 5, kH);
  std::vector<float> img(kP), vec(pinpoint::flight::kVectorInputs), cr(5), h(kH), a(3);
  for (int e = 0; e < static_cast<int>(lengths.size()); ++e) {
    r.begin_episode();
    for (int t = 0; t < lengths[e]; ++t) {
      const float c = code(e, t);
      std::fill(img.begin(), img.end(), c);
      vec = {c, -c, 0.5f * c, 0.25f * c, -0.5f * c, 1.0f, 2.0f, c + 7.0f};
      std::fill(cr.begin(), cr.end(), c + 0.5f);
      std::fill(h.begin(), h.end(), t == 0 ? 0.0f : c);
      a = {c, c, c};
      r.add_step(StepRecord{img.data(), vec.data(), cr.data(), h.data(), a.data(), -c, 0.0f, 1.0f, 0.0f});
    }
    r.end_episode(true, 0.0f);
  }
  return r;
}

}  // namespace

TEST(PpoRollout, EpisodesAreCutIntoWindows) {
  const RolloutStorage r = make({130, 60, 7});
  EXPECT_EQ(r.episodes(), 3);
  EXPECT_EQ(r.steps(), 197);
  const auto w = make_windows(r, 60);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[0].start, 0);
  EXPECT_EQ(w[1].start, 60);
  EXPECT_EQ(w[2].start, 120);
  EXPECT_EQ(w[2].length, 10);
  EXPECT_EQ(w[3].episode, 1);
  EXPECT_EQ(w[3].length, 60);
  EXPECT_EQ(w[4].length, 7);
}

TEST(PpoRollout, BatchStartsFromStoredHiddenStateAndMasksPadding) {
  const RolloutStorage r = make({130, 7});
  const auto w = make_windows(r, 60);  // (0,0,60) (0,60,60) (0,120,10) (1,0,7)
  WindowBatch<float> b;
  fill_batch(r, {w[1], w[2], w[3], Window{}}, 60, b);
  ASSERT_EQ(b.B, 4);
  EXPECT_EQ(b.h0(5, 0), code(0, 60));  // hidden state stored at step 60
  EXPECT_EQ(b.h0(5, 1), code(0, 120));
  EXPECT_EQ(b.h0(5, 2), 0.0f);  // episode start: zero state
  EXPECT_EQ(b.h0(5, 3), 0.0f);  // empty window
  // Time-major columns t * B + b.
  EXPECT_EQ(b.image(17, 3 * 4 + 0), code(0, 63));
  EXPECT_EQ(b.action(2, 9 * 4 + 1), code(0, 129));
  EXPECT_EQ(b.vec(1, 6 * 4 + 2), -code(1, 6));
  EXPECT_EQ(b.vec(7, 6 * 4 + 2), code(1, 6) + 7.0f);  // the context rows travel too
  EXPECT_EQ(b.critic(4, 0), code(0, 60) + 0.5f);
  EXPECT_EQ(b.logp_old(0, 4 * 4 + 2), -code(1, 4));
  double valid = b.valid.sum();
  EXPECT_EQ(valid, 60 + 10 + 7);
  EXPECT_EQ(b.valid(0, 9 * 4 + 1), 1.0f);
  EXPECT_EQ(b.valid(0, 10 * 4 + 1), 0.0f);
  EXPECT_EQ(b.image(0, 10 * 4 + 1), 0.0f);
  EXPECT_EQ(b.keep.minCoeff(), 1.0f);  // windows never cross an episode
}

TEST(PpoRollout, MinibatchesHaveEqualWidthAndCoverEveryWindowOnce) {
  const RolloutStorage r = make({130, 60, 7, 200, 45, 61, 1});
  const auto w = make_windows(r, 60);
  ASSERT_EQ(w.size(), 13u);
  Rng rng(9);
  const auto mbs = make_minibatches(w, 4, rng);
  ASSERT_EQ(mbs.size(), 4u);
  std::set<std::pair<int, int>> seen;
  int empty = 0;
  for (const auto& mb : mbs) {
    EXPECT_EQ(mb.size(), 4u);
    for (const auto& x : mb) {
      if (x.episode < 0) {
        ++empty;
      } else {
        EXPECT_TRUE(seen.insert({x.episode, x.start}).second);
      }
    }
  }
  EXPECT_EQ(seen.size(), 13u);
  EXPECT_EQ(empty, 3);
  // Same seed, same order; another seed, another order.
  Rng a(9), b(10);
  const auto m1 = make_minibatches(w, 4, a);
  const auto m2 = make_minibatches(w, 4, b);
  EXPECT_EQ(m1[0][0].episode * 1000 + m1[0][0].start, mbs[0][0].episode * 1000 + mbs[0][0].start);
  bool differs = false;
  for (std::size_t i = 0; i < 4; ++i) {
    differs = differs || m1[0][i].episode != m2[0][i].episode || m1[0][i].start != m2[0][i].start;
  }
  EXPECT_TRUE(differs);
}

TEST(PpoRollout, AppendKeepsEpisodesAndComputeFillsTargets) {
  RolloutStorage a = make({5, 3});
  const RolloutStorage b = make({4});
  a.append(b);
  EXPECT_EQ(a.episodes(), 3);
  EXPECT_EQ(a.episode_start(2), 8);
  EXPECT_EQ(a.episode_length(2), 4);
  EXPECT_EQ(a.action(8)[0], code(0, 0));  // b's first step
  ReturnsConfig c;
  c.gamma = 0.5;
  a.compute(c, false);
  // Rewards 1 per step, values 0: R_t = sum 0.5^k over the rest of the episode.
  EXPECT_NEAR(a.value_target(8), 1.0 + 0.5 + 0.25 + 0.125, 1e-6);
  EXPECT_NEAR(a.value_target(4), 1.0, 1e-6);
  EXPECT_NEAR(a.advantage(0), 1.9375, 1e-6);
  a.compute(c, true);  // normalised advantages: zero mean, unit variance over all steps
  double m = 0.0, v = 0.0;
  for (long t = 0; t < a.steps(); ++t) m += a.advantage(t);
  m /= static_cast<double>(a.steps());
  for (long t = 0; t < a.steps(); ++t) v += (a.advantage(t) - m) * (a.advantage(t) - m);
  EXPECT_NEAR(m, 0.0, 1e-6);
  EXPECT_NEAR(v / static_cast<double>(a.steps()), 1.0, 1e-5);
  EXPECT_NEAR(a.value_target(8), 1.875, 1e-6);  // targets are not normalised
}

// Adam against its closed-form first steps, convergence on a quadratic, gradient-norm
// clipping, and resuming from a step count and moments.
#include <gtest/gtest.h>

#include <cmath>

#include "ground/ppo/adam.hpp"

using namespace pinpoint;
using namespace pinpoint::ppo;

TEST(PpoAdam, FirstStepIsLrTimesSignAndConverges) {
  nn::Vec<float> w(3), g(3);
  w << 1.0f, -2.0f, 0.5f;
  nn::ParamList<float> ps{{"w", w.data(), g.data(), 3}};
  Adam adam(ps, AdamConfig{});
  g << 0.3f, -4.0f, 1e-3f;
  adam.step(0.01);
  // Bias-corrected first step: -lr * g / (|g| + eps') = -lr * sign(g).
  EXPECT_NEAR(w[0], 1.0 - 0.01, 1e-6);
  EXPECT_NEAR(w[1], -2.0 + 0.01, 1e-6);
  EXPECT_NEAR(w[2], 0.5 - 0.01, 1e-4);
  for (int i = 0; i < 3000; ++i) {  // minimise 1/2 |w - c|^2
    g << w[0] - 3.0f, w[1] + 1.0f, w[2];
    adam.step(0.01);
  }
  EXPECT_NEAR(w[0], 3.0, 1e-2);
  EXPECT_NEAR(w[1], -1.0, 1e-2);
  EXPECT_NEAR(w[2], 0.0, 1e-2);
  EXPECT_EQ(adam.steps(), 3001);
}

TEST(PpoAdam, GradNormClipping) {
  nn::Vec<float> a(2), ga(2), b(1), gb(1);
  nn::ParamList<float> ps{{"a", a.data(), ga.data(), 2}, {"b", b.data(), gb.data(), 1}};
  ga << 3.0f, 0.0f;
  gb << 4.0f;
  EXPECT_NEAR(grad_norm(ps), 5.0, 1e-6);
  EXPECT_NEAR(clip_grad_norm(ps, 10.0), 5.0, 1e-6);  // below the limit: unchanged
  EXPECT_EQ(ga[0], 3.0f);
  EXPECT_NEAR(clip_grad_norm(ps, 1.0), 5.0, 1e-6);
  EXPECT_NEAR(grad_norm(ps), 1.0, 1e-6);
  EXPECT_NEAR(ga[0], 0.6, 1e-6);
  EXPECT_NEAR(gb[0], 0.8, 1e-6);
  ga << 30.0f, 40.0f;
  EXPECT_NEAR(clip_grad_norm(ps, 0.0), std::sqrt(2500.0 + 0.64), 1e-3);  // 0: disabled
  EXPECT_EQ(ga[0], 30.0f);
}

// Resume: a fresh optimiser given the step count and the moments continues exactly like
// the one that took those steps (the bias corrections depend on the count).
TEST(PpoAdam, SetStepsWithTheMomentsContinuesBitIdentically) {
  nn::Vec<float> wa(2), ga(2), wb(2), gb(2);
  wa << 1.0f, -1.0f;
  nn::ParamList<float> pa{{"w", wa.data(), ga.data(), 2}};
  Adam a(pa, AdamConfig{});
  for (int i = 0; i < 7; ++i) {
    ga << 0.1f * static_cast<float>(i + 1), -0.3f;
    a.step(0.01);
  }
  wb = wa;
  nn::ParamList<float> pb{{"w", wb.data(), gb.data(), 2}};
  Adam b(pb, AdamConfig{});
  b.set_steps(a.steps());
  b.m() = a.m();
  b.v() = a.v();
  ga << 0.5f, 0.25f;
  gb = ga;
  a.step(0.01);
  b.step(0.01);
  EXPECT_EQ(wa[0], wb[0]);
  EXPECT_EQ(wa[1], wb[1]);
  EXPECT_EQ(b.steps(), 8);
  // Without the count the first step's bias correction differs.
  nn::Vec<float> wc = wb, gc = ga;
  nn::ParamList<float> pc{{"w", wc.data(), gc.data(), 2}};
  Adam c(pc, AdamConfig{});
  c.m() = a.m();
  c.v() = a.v();
  c.step(0.01);
  EXPECT_NE(wc[0], wa[0]);
}

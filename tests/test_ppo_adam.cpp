// Adam against its closed-form first steps, convergence on a quadratic, and
// gradient-norm clipping.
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

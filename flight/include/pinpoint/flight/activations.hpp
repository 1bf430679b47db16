// pinpoint/flight/activations.hpp - the one tanh and the one sigmoid of the project.
//
// Standalone header (depends on nothing but the language): the flight module and the
// trainer (ground/) both include it, so that the function trained is the function flown.
//
// tanh_f32: odd 13/6-degree rational interpolant p(x)/q(x) (the coefficients are those of
//   Eigen's generic_fast_tanh_float), evaluated in float32 in the order written below
//   (Horner, one multiply and one add per coefficient: compile with -ffp-contract=off so
//   that no FMA changes the rounding). Inputs are clamped to [-9, 9]; |x| < 4e-4 returns x.
//   Accuracy: a few ulp against the true tanh on [-9, 9]; |tanh_f32(x)| <= 1 everywhere.
//   NaN in gives NaN out (the executive never feeds NaN: inputs are checked first).
// sigmoid_f32(x) = 0.5 + 0.5 * tanh_f32(0.5 * x): the exact identity, so one approximation.
// Derivatives for training: d tanh/dx = 1 - y^2 and d sigmoid/dx = s (1 - s), evaluated at
//   the approximated outputs y, s (the approximation error, a few ulp, is below float noise).
//
// All functions are constexpr, so that tables derived from them (the fixed-point tanh
// table in activations_q15.hpp) are computed by the compiler from this very formula.
#pragma once

namespace pinpoint::flight {

inline constexpr float kTanhClamp = 9.0f;           // tanh_f32(+-9) = +-1 in float32
inline constexpr float kTanhLinearBelow = 4.0e-4f;  // tanh(x) = x to float precision

// The rational interpolant p(x)/q(x) clamped to [-1, 1], for |x| <= kTanhClamp: the
// one place of the coefficients (the trainer's vectorised twin calls it too).
constexpr float tanh_f32_rational(float x) {
  const float x2 = x * x;
  float p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  float q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  float y = p / q;
  if (y > 1.0f) {
    y = 1.0f;
  }
  if (y < -1.0f) {
    y = -1.0f;
  }
  return y;
}

constexpr float tanh_f32(float x) {
  if (x > kTanhClamp) {
    x = kTanhClamp;
  }
  if (x < -kTanhClamp) {
    x = -kTanhClamp;
  }
  if (x < kTanhLinearBelow && x > -kTanhLinearBelow) {
    return x;
  }
  return tanh_f32_rational(x);
}

constexpr float sigmoid_f32(float x) { return 0.5f + 0.5f * tanh_f32(0.5f * x); }

}  // namespace pinpoint::flight

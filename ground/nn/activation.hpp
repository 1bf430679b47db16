// ground/nn/activation.hpp - the activations of the trainer, per scalar type.
//
// float: exactly the flight module's tanh_f32 / sigmoid_f32 (activations.hpp), so that
//   the trained function is the flown function. Backward uses 1 - y^2 and s (1 - s) at
//   the approximated outputs, as that header documents (the slope of the rational
//   approximation differs from 1 - y^2 by at most 1.3e-7 absolute: below float noise).
// double: the exact tanh (sigmoid = 0.5 + 0.5 tanh(x / 2), the same identity). Its slope
//   IS 1 - y^2, so the finite-difference checks in double test the backward passes
//   exactly; a double twin of the rational formula would fail them by up to 1.3e-7
//   absolute (70 % relative near the clamp), which says nothing about the backprop.
#pragma once

#include <cmath>

#include "pinpoint/flight/activations.hpp"

namespace pinpoint::nn {

template <class S>
struct Act;

// tanh_f32 of flight/activations.hpp written without branches (selects), so that the
// compiler vectorises the array loops; the same operations in the same order give the
// same bits for every non-NaN input (tests/test_nn_layers.cpp compares them).
inline float tanh_f32_branchless(float x) {
  namespace fl = pinpoint::flight;
  x = x > fl::kTanhClamp ? fl::kTanhClamp : x;
  x = x < -fl::kTanhClamp ? -fl::kTanhClamp : x;
  const float ax = x < 0.0f ? -x : x;  // |x|: the same test as the flight's two compares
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
  y = y > 1.0f ? 1.0f : y;
  y = y < -1.0f ? -1.0f : y;
  return ax < fl::kTanhLinearBelow ? x : y;
}

template <>
struct Act<float> {
  static float tanh(float x) { return pinpoint::flight::tanh_f32(x); }
  static float sigmoid(float x) { return pinpoint::flight::sigmoid_f32(x); }
  // In place over n contiguous values.
  static void tanh_n(float* v, long n) {
    for (long i = 0; i < n; ++i) {
      v[i] = tanh_f32_branchless(v[i]);
    }
  }
  static void sigmoid_n(float* v, long n) {
    for (long i = 0; i < n; ++i) {
      v[i] = 0.5f + 0.5f * tanh_f32_branchless(0.5f * v[i]);
    }
  }
};

template <>
struct Act<double> {
  static double tanh(double x) { return std::tanh(x); }
  static double sigmoid(double x) { return 0.5 + 0.5 * std::tanh(0.5 * x); }
  static void tanh_n(double* v, long n) {
    for (long i = 0; i < n; ++i) {
      v[i] = tanh(v[i]);
    }
  }
  static void sigmoid_n(double* v, long n) {
    for (long i = 0; i < n; ++i) {
      v[i] = sigmoid(v[i]);
    }
  }
};

}  // namespace pinpoint::nn

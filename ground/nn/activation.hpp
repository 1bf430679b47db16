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
  const float y = fl::tanh_f32_rational(x);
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

// pinpoint/flight/kernels.hpp - the layer kernels: free functions over constexpr shapes.
//
// Each kernel does one job over the arithmetic A (arith.hpp) and a shape type
// (shapes.hpp); scratch is passed in by the caller and sized by the kernel's constexpr
// *_scratch_size() twin. No kernel allocates, branches on data for control flow, or
// validates weights (init() did). Loop bounds are all compile-time constants.
//
// Overflow budgets (fixed path): every product is int16 * int16, |p| <= 2^30; the
// aligned bias is below 2^61 (weights.hpp); fan_in * 2^30 + 2^61 < 2^63 is asserted
// per kernel, so the int64 accumulators cannot overflow for any weights and inputs.
#pragma once

#include <cstdint>

#include "pinpoint/flight/arith.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::flight {

template <int FanIn>
constexpr bool accumulator_fits_i64() {
  constexpr std::int64_t kMaxProduct = std::int64_t{1} << 30;  // 32768 * 32768
  constexpr std::int64_t kMaxBias = std::int64_t{1} << 61;
  return FanIn > 0 && static_cast<std::int64_t>(FanIn) <= (INT64_MAX - kMaxBias) / kMaxProduct;
}

template <class S>
constexpr int conv3x3_scratch_size() {
  return S::kOutPlane;  // accumulators of one output channel
}

// 3x3 convolution, PyTorch padding=1, stride S::kStride, tanh.
// in:  padded input  [InC][InH + 2][InW + 2] (zero border; interior = activations)
// out: OutPadded ? padded output [OutC][OutH + 2][OutW + 2] (border not written)
//                : flat output [OutC][OutH][OutW]
// scratch: conv3x3_scratch_size<S>() accumulators.
// Per output the sum runs over (ci, ky, kx) in index order, then the bias is added.
template <class S, class A, bool OutPadded>
// NOLINTNEXTLINE(readability-function-cognitive-complexity): the convolution's loop nest (out channel, row, column, in channel, taps) is the kernel; split, it would lose the inlining the cycle budget counts on
void conv3x3_tanh(const LayerOf<S, typename A::weight_t, typename A::bias_t>& p, int input_frac,
                  const typename A::act_t* in, typename A::act_t* out, typename A::acc_t* scratch) {
  static_assert(accumulator_fits_i64<S::kFanIn>(), "conv accumulator budget");
  using acc_t = typename A::acc_t;
  for (int co = 0; co < S::kOutC; ++co) {
    for (int i = 0; i < S::kOutPlane; ++i) {
      scratch[i] = acc_t{0};
    }
    for (int ci = 0; ci < S::kInC; ++ci) {
      for (int ky = 0; ky < 3; ++ky) {
        for (int kx = 0; kx < 3; ++kx) {
          const typename A::weight_t w = p.weight[((co * S::kInC + ci) * 3 + ky) * 3 + kx];
          const typename A::act_t* base = in + ci * S::kPaddedInPlane + ky * S::kPaddedInW + kx;
          for (int oy = 0; oy < S::kOutH; ++oy) {
            const typename A::act_t* row = base + oy * S::kStride * S::kPaddedInW;
            acc_t* acc = scratch + oy * S::kOutW;
            for (int ox = 0; ox < S::kOutW; ++ox) {
              acc[ox] = A::mac(acc[ox], w, row[ox * S::kStride]);
            }
          }
        }
      }
    }
    for (int oy = 0; oy < S::kOutH; ++oy) {
      for (int ox = 0; ox < S::kOutW; ++ox) {
        const typename A::act_t y =
            A::tanh(A::finish(scratch[oy * S::kOutW + ox], p.bias[co], p.q, input_frac));
        if (OutPadded) {
          out[co * S::kPaddedOutPlane + (oy + 1) * S::kPaddedOutW + (ox + 1)] = y;
        } else {
          out[co * S::kOutPlane + oy * S::kOutW + ox] = y;
        }
      }
    }
  }
}

// Fully connected, pre-activation out: out[o] = sum_i W[o][i] x[i] + b[o].
template <class S, class A>
void fc_pre(const LayerOf<S, typename A::weight_t, typename A::bias_t>& p, int input_frac,
            const typename A::act_t* in, typename A::pre_t* out) {
  static_assert(accumulator_fits_i64<S::kFanIn>(), "fc accumulator budget");
  for (int o = 0; o < S::kOut; ++o) {
    out[o] =
        A::finish(A::template dot<S::kIn>(p.weight + o * S::kIn, in), p.bias[o], p.q, input_frac);
  }
}

// Fully connected with tanh.
template <class S, class A>
void fc_tanh(const LayerOf<S, typename A::weight_t, typename A::bias_t>& p, int input_frac,
             const typename A::act_t* in, typename A::act_t* out) {
  static_assert(accumulator_fits_i64<S::kFanIn>(), "fc accumulator budget");
  for (int o = 0; o < S::kOut; ++o) {
    out[o] = A::tanh(
        A::finish(A::template dot<S::kIn>(p.weight + o * S::kIn, in), p.bias[o], p.q, input_frac));
  }
}

template <class S>
constexpr int gru_scratch_size() {
  return 2 * S::kGates;  // gi = W_ih x + b_ih, gh = W_hh h + b_hh
}

// One GRU step, PyTorch's equations:
//   r = sigmoid(gi_r + gh_r), z = sigmoid(gi_z + gh_z), n = tanh(gi_n + r * gh_n),
//   h' = (1 - z) * n + z * h   (evaluated as n + z * (h - n)).
// x: [In] activations; h: [Hidden] state, updated in place; scratch: gru_scratch_size.
template <class S, class A, class IhLayer, class HhLayer>
void gru_step(const IhLayer& ih, const HhLayer& hh, const typename A::act_t* x,
              typename A::act_t* h, typename A::pre_t* scratch) {
  static_assert(IhLayer::kWeights == S::kWeightsIh && HhLayer::kWeights == S::kWeightsHh,
                "GRU layer shapes");
  static_assert(accumulator_fits_i64<S::kIn>() && accumulator_fits_i64<S::kHidden>(),
                "GRU accumulator budget");
  typename A::pre_t* gi = scratch;
  typename A::pre_t* gh = scratch + S::kGates;
  for (int j = 0; j < S::kGates; ++j) {
    gi[j] = A::finish(A::template dot<S::kIn>(ih.weight + j * S::kIn, x), ih.bias[j], ih.q,
                      fx::kActFrac);
  }
  for (int j = 0; j < S::kGates; ++j) {
    gh[j] = A::finish(A::template dot<S::kHidden>(hh.weight + j * S::kHidden, h), hh.bias[j], hh.q,
                      fx::kActFrac);
  }
  constexpr int kH = S::kHidden;
  for (int i = 0; i < kH; ++i) {
    const typename A::act_t r = A::sigmoid(A::add(gi[i], gh[i]));
    const typename A::act_t z = A::sigmoid(A::add(gi[kH + i], gh[kH + i]));
    const typename A::act_t n = A::tanh(A::add(gi[2 * kH + i], A::gate_mul(r, gh[2 * kH + i])));
    h[i] = A::blend(z, n, h[i]);
  }
}

}  // namespace pinpoint::flight

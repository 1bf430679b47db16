// pinpoint/flight/activations_q15.hpp - integer-only tanh and sigmoid of the fixed path.
//
// Input: a Q15.16 int32 pre-activation (fx::kPreFrac). Output: Q0.15 int16.
// tanh_q15: odd-symmetric piecewise-linear interpolation of a 257-entry table of
//   tanh_f32 (activations.hpp) on [0, 8] with step 1/32; the table is computed by the
//   compiler from tanh_f32 itself, rounded to nearest into Q0.15 (saturated to 32767),
//   so the fixed path approximates the very function the trainer uses. |x| >= 8 gives
//   +-32767. Interpolation: T[i] + round((T[i+1] - T[i]) * r / 2^11), ties away from 0.
//   Error against tanh_f32: at most kTanhQ15MaxErrorLsb LSB (checked by the tests).
// sigmoid_q15(x) = round((32768 + tanh_q15(x / 2)) / 2), saturated to 32767: the same
//   identity as sigmoid_f32. x / 2 is taken exactly by reading x as Q15.17.
#pragma once

#include <array>
#include <cstdint>

#include "pinpoint/flight/activations.hpp"
#include "pinpoint/flight/fixed_point.hpp"

namespace pinpoint::flight::fx {

inline constexpr int kTanhTableSteps = 256;    // table points at i / 32, i = 0..256
inline constexpr int kTanhTableStepLog2 = 5;   // 32 steps per unit
inline constexpr int kTanhQ15MaxErrorLsb = 4;  // budget used by the tests

constexpr std::array<std::int16_t, kTanhTableSteps + 1> make_tanh_table() {
  std::array<std::int16_t, kTanhTableSteps + 1> t{};
  for (int i = 0; i <= kTanhTableSteps; ++i) {
    const float x = static_cast<float>(i) / 32.0f;
    // cppcheck-suppress containerOutOfBounds ; i <= kTanhTableSteps indexes the kTanhTableSteps + 1 points
    t[static_cast<std::size_t>(i)] = quantise_i16(static_cast<double>(tanh_f32(x)), kActFrac);
  }
  return t;
}

inline constexpr std::array<std::int16_t, kTanhTableSteps + 1> kTanhTable = make_tanh_table();

// tanh of x with in_frac fractional bits (in_frac >= 6), as Q0.15.
template <int InFrac>
constexpr std::int16_t tanh_q15_frac(std::int32_t x) {
  static_assert(InFrac > kTanhTableStepLog2 && InFrac < 31, "table step needs fraction bits");
  constexpr int kShift = InFrac - kTanhTableStepLog2;
  constexpr std::int64_t kHalf = std::int64_t{1} << (kShift - 1);
  const bool negative = x < 0;
  const std::int64_t ax = negative ? -std::int64_t{x} : std::int64_t{x};
  const std::int64_t index = ax >> kShift;
  std::int64_t y = 32767;
  if (index < kTanhTableSteps) {
    const std::int64_t r = ax & ((std::int64_t{1} << kShift) - 1);
    const std::int64_t t0 = kTanhTable[static_cast<std::size_t>(index)];
    const std::int64_t t1 = kTanhTable[static_cast<std::size_t>(index + 1)];
    const std::int64_t d = t1 - t0;  // >= 0: tanh_f32 is non-decreasing
    y = t0 + ((d * r + kHalf) >> kShift);
  }
  return saturate_i16(negative ? -y : y);
}

constexpr std::int16_t tanh_q15(std::int32_t pre) { return tanh_q15_frac<kPreFrac>(pre); }

constexpr std::int16_t sigmoid_q15(std::int32_t pre) {
  const std::int32_t t = tanh_q15_frac<kPreFrac + 1>(pre);
  return saturate_i16((std::int64_t{32768} + t + 1) >> 1);
}

}  // namespace pinpoint::flight::fx

// pinpoint/flight/fixed_point.hpp - the fixed-point arithmetic of the flight module.
//
// Shared, bit for bit, by the flight inference path and the ground quantiser
// (ground/export): the ground never re-implements a rounding.
//
// Formats (Qm.f = signed, m integer bits, f fractional bits; value = integer * 2^-f):
//   network input activations   int16  Q4.11   (kInputFrac = 11, range [-16, 16); trained
//                                              image statistics put pixels at about +-10)
//   hidden activations (tanh)   int16  Q0.15   (kActFrac = 15, range [-1, 1))
//   gate and layer pre-activations, action output
//                               int32  Q15.16  (kPreFrac = 16, range [-32768, 32768))
//   weights                     int16  Q(15-f).f with one power-of-two exponent f per
//                               tensor (chosen by the quantiser, stored in the blob)
//   biases                      int32  Q(31-f).f, one exponent per tensor
//   accumulators                int64, fractional bits = weight f + input f
//
// One rounding mode everywhere: round to nearest, ties away from zero. Every narrowing
// saturates to the destination range (no wrap-around anywhere).
//
// Right shifts of negative signed integers are arithmetic (guaranteed by GCC, checked
// below); every function is total over the stated input domain (no undefined behaviour).
#pragma once

#include <cstdint>
#include <limits>

namespace pinpoint::flight::fx {

// cppcheck-suppress shiftNegativeLHS ; this assertion is what checks the compiler's behaviour here
static_assert((-1 >> 1) == -1, "arithmetic right shift of signed integers is required");

inline constexpr int kInputFrac = 11;
inline constexpr int kActFrac = 15;
inline constexpr int kPreFrac = 16;
// Allowed per-tensor exponents (validated by init(); the quantiser never exceeds them).
inline constexpr int kMinWeightFrac = 0;
inline constexpr int kMaxWeightFrac = 30;
inline constexpr int kMinBiasFrac = 0;

constexpr std::int16_t saturate_i16(std::int64_t v) {
  if (v > std::numeric_limits<std::int16_t>::max()) {
    return std::numeric_limits<std::int16_t>::max();
  }
  if (v < std::numeric_limits<std::int16_t>::min()) {
    return std::numeric_limits<std::int16_t>::min();
  }
  return static_cast<std::int16_t>(v);
}

constexpr std::int32_t saturate_i32(std::int64_t v) {
  if (v > std::numeric_limits<std::int32_t>::max()) {
    return std::numeric_limits<std::int32_t>::max();
  }
  if (v < std::numeric_limits<std::int32_t>::min()) {
    return std::numeric_limits<std::int32_t>::min();
  }
  return static_cast<std::int32_t>(v);
}

// v * 2^-s rounded to nearest, ties away from zero. Contract: 0 <= s <= 62; any v.
// (gemmlowp's RoundingDivideByPOT, overflow-free: no v + half.)
constexpr std::int64_t rounding_shift_right(std::int64_t v, int s) {
  if (s <= 0) {
    return v;
  }
  const std::int64_t mask = (std::int64_t{1} << s) - 1;
  const std::int64_t remainder = v & mask;
  const std::int64_t threshold = (mask >> 1) + (v < 0 ? 1 : 0);
  return (v >> s) + (remainder > threshold ? 1 : 0);
}

// v * 2^s saturated to the int64 range. Contract: 0 <= s <= 62.
constexpr std::int64_t saturating_shift_left(std::int64_t v, int s) {
  const std::int64_t limit = std::numeric_limits<std::int64_t>::max() >> s;
  if (v > limit) {
    return std::numeric_limits<std::int64_t>::max();
  }
  if (v < -limit) {
    return std::numeric_limits<std::int64_t>::min();
  }
  return v * (std::int64_t{1} << s);
}

// Re-express v (with from_frac fractional bits) with to_frac fractional bits: rounding
// right shift or saturating left shift. Contract: |from_frac - to_frac| <= 62.
constexpr std::int64_t rescale(std::int64_t v, int from_frac, int to_frac) {
  return from_frac >= to_frac ? rounding_shift_right(v, from_frac - to_frac)
                              : saturating_shift_left(v, to_frac - from_frac);
}

// Requantise: an accumulator with acc_frac fractional bits to a Q15.16 int32
// pre-activation, rounded, saturated. Contract: |acc_frac - 16| <= 62.
constexpr std::int32_t requantise_pre(std::int64_t acc, int acc_frac) {
  return saturate_i32(rescale(acc, acc_frac, kPreFrac));
}

// Saturating rounding multiply-high in Q0.15: round(a * b * 2^-15), saturated to int16
// (only -1 * -1 saturates, to 32767). ARM's SQRDMULH on 16-bit lanes, ties away from 0.
constexpr std::int16_t sat_rounding_mul_q15(std::int16_t a, std::int16_t b) {
  const std::int64_t product = std::int64_t{a} * std::int64_t{b};
  return saturate_i16(rounding_shift_right(product, kActFrac));
}

// A Q15 activation a times a Q15.16 pre-activation g, as a Q15.16 pre-activation.
constexpr std::int32_t mul_q15_pre(std::int16_t a, std::int32_t g) {
  const std::int64_t product = std::int64_t{a} * std::int64_t{g};
  return saturate_i32(rounding_shift_right(product, kActFrac));
}

constexpr std::int32_t add_sat_i32(std::int32_t a, std::int32_t b) {
  return saturate_i32(std::int64_t{a} + std::int64_t{b});
}

// 2^f as a double, exact for 0 <= f <= 62 (bounded loop, no libm).
constexpr double pow2(int f) {
  double p = 1.0;
  for (int i = 0; i < f && i < 62; ++i) {
    p *= 2.0;
  }
  return p;
}

// Round-to-nearest (ties away from zero) of v * 2^frac into an integer of the range
// [lo, hi], saturating. NaN maps to 0. Used by the ground quantiser (double precision).
constexpr std::int64_t quantise_double(double v, int frac, std::int64_t lo, std::int64_t hi) {
  if (!(v == v)) {
    return 0;
  }
  const double scaled = v * pow2(frac);
  if (scaled >= static_cast<double>(hi)) {
    return hi;
  }
  if (scaled <= static_cast<double>(lo)) {
    return lo;
  }
  // |scaled| < 2^31 here for the int16/int32 ranges used, so +0.5 is exact enough for
  // ties: scaled is a double with at least 21 fractional bits in this range.
  // NOLINTBEGIN(bugprone-incorrect-roundings): the callers pass float values (24-bit significands)
  // scaled by a power of two, for which scaled + 0.5 is exact in double: this is round half away.
  const std::int64_t t = scaled >= 0.0 ? static_cast<std::int64_t>(scaled + 0.5)
                                       : -static_cast<std::int64_t>(-scaled + 0.5);
  // NOLINTEND(bugprone-incorrect-roundings)
  return t < lo ? lo : (t > hi ? hi : t);
}

constexpr std::int16_t quantise_i16(double v, int frac) {
  return static_cast<std::int16_t>(quantise_double(v, frac, -32767, 32767));
}

constexpr std::int32_t quantise_i32(double v, int frac) {
  return static_cast<std::int32_t>(quantise_double(v, frac, -2147483647LL, 2147483647LL));
}

// The flight boundary quantiser: a float input (already normalised) to Q4.11, round to
// nearest ties away from zero, saturated to [-32768, 32767]; NaN maps to 0. Float-only
// arithmetic: v * 2^kInputFrac is exact (power of two) and, below 2^15 in magnitude,
// + 0.5 is exact too, so truncation gives the correctly rounded result.
constexpr std::int16_t quantise_input(float v) {
  if (!(v == v)) {
    return 0;
  }
  const float scaled = v * static_cast<float>(1 << kInputFrac);
  if (scaled >= 32767.0f) {
    return 32767;
  }
  if (scaled <= -32768.0f) {
    return -32768;
  }
  // NOLINTBEGIN(bugprone-incorrect-roundings): kept, though real at one edge: the largest float
  // below half an LSB (scaled = 0.5 - 2^-25) gives 1, not 0, as the float sum rounds up. The
  // trainer and the export share this function, and a change would change the flight's bits.
  const std::int32_t t = scaled >= 0.0f ? static_cast<std::int32_t>(scaled + 0.5f)
                                        : -static_cast<std::int32_t>(-scaled + 0.5f);
  // NOLINTEND(bugprone-incorrect-roundings)
  return saturate_i16(t);
}

// The largest exponent f (kMinWeightFrac..max_frac) such that max_abs * 2^f still rounds
// into [-limit, limit]: the per-tensor power-of-two format of the quantiser.
constexpr int choose_frac(double max_abs, std::int64_t limit, int max_frac) {
  int f = 0;
  for (int c = 0; c <= max_frac; ++c) {
    if (max_abs * pow2(c) + 0.5 < static_cast<double>(limit)) {
      f = c;
    }
  }
  return f;
}

}  // namespace pinpoint::flight::fx

// pinpoint/flight/arith.hpp - the two arithmetics the one network template runs on.
//
// An arithmetic A provides the types (weight_t, bias_t, act_t, acc_t, pre_t), the blob
// type and the handful of scalar operations the kernels are written in. ArithF32 is
// IEEE float32 (build with -ffp-contract=off; the order of every sum is the order
// written here). ArithQ15 is integer-only (fixed_point.hpp formats): int16 weights and
// activations, int64 accumulators, int32 Q15.16 pre-activations.
#pragma once

#include <cstdint>

#include "pinpoint/flight/activations.hpp"
#include "pinpoint/flight/activations_q15.hpp"
#include "pinpoint/flight/fixed_point.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::flight {

struct ArithF32 {
  using weight_t = float;
  using bias_t = float;
  using act_t = float;
  using acc_t = float;
  using pre_t = float;
  using Blob = WeightBlobF32;
  static constexpr const char* kName = "f32";

  // A normalised network input into an activation (identity).
  static act_t input(float u) { return u; }
  static acc_t mac(acc_t acc, weight_t w, act_t x) { return acc + w * x; }
  // Dot product in a fixed order: four interleaved partial sums over i = 4k + lane,
  // combined as ((s0 + s1) + (s2 + s3)), then the tail (N mod 4) in index order.
  template <int N>
  static acc_t dot(const weight_t* w, const act_t* x) {
    float s0 = 0.0f;
    float s1 = 0.0f;
    float s2 = 0.0f;
    float s3 = 0.0f;
    constexpr int kBody = N - N % 4;
    for (int i = 0; i < kBody; i += 4) {
      s0 = s0 + w[i] * x[i];
      s1 = s1 + w[i + 1] * x[i + 1];
      s2 = s2 + w[i + 2] * x[i + 2];
      s3 = s3 + w[i + 3] * x[i + 3];
    }
    float tail = 0.0f;
    for (int i = kBody; i < N; ++i) {
      tail = tail + w[i] * x[i];
    }
    return ((s0 + s1) + (s2 + s3)) + tail;
  }
  static pre_t finish(acc_t acc, bias_t b, const TensorExponents& /*q*/, int /*input_frac*/) {
    return acc + b;
  }
  static act_t tanh(pre_t p) { return tanh_f32(p); }
  static act_t sigmoid(pre_t p) { return sigmoid_f32(p); }
  static pre_t add(pre_t a, pre_t b) { return a + b; }
  static pre_t gate_mul(act_t r, pre_t g) { return r * g; }
  // GRU update h' = (1 - z) n + z h, evaluated as n + z (h - n).
  static act_t blend(act_t z, act_t n, act_t h) { return n + z * (h - n); }
  static float pre_to_float(pre_t p) { return p; }
  static float act_to_float(act_t a) { return a; }
};

struct ArithQ15 {
  using weight_t = std::int16_t;
  using bias_t = std::int32_t;
  using act_t = std::int16_t;
  using acc_t = std::int64_t;
  using pre_t = std::int32_t;
  using Blob = WeightBlobQ15;
  static constexpr const char* kName = "q15";

  // The boundary quantiser: normalised float to Q4.11 (the only float on the way in).
  static act_t input(float u) { return fx::quantise_input(u); }
  static acc_t mac(acc_t acc, weight_t w, act_t x) {
    // NOLINTNEXTLINE(bugprone-implicit-widening-of-multiplication-result): int16 x int16 is exact in int32 (|p| <= 2^30), the targets' one-instruction Q15 multiply
    return acc + std::int64_t{std::int32_t{w} * std::int32_t{x}};
  }
  template <int N>
  static acc_t dot(const weight_t* w, const act_t* x) {
    std::int64_t acc = 0;
    for (int i = 0; i < N; ++i) {
      // NOLINTNEXTLINE(bugprone-implicit-widening-of-multiplication-result): int16 x int16 is exact in int32 (|p| <= 2^30)
      acc += std::int32_t{w[i]} * std::int32_t{x[i]};
    }
    return acc;
  }
  // Bias aligned to the accumulator (exact left shift: init() guarantees
  // acc_frac - 30 <= bias_frac <= acc_frac), then requantised to Q15.16. The exponents are
  // read clamped into those windows, which leaves a validated blob's results unchanged: a
  // bit flipped in the blob after init() (the scrub catches it within two passes) must
  // give wrong numbers until then, never an undefined shift or an int64 overflow.
  static pre_t finish(acc_t acc, bias_t b, const TensorExponents& q, int input_frac) {
    const int acc_frac =
        clamp_int(q.weight_frac, fx::kMinWeightFrac, fx::kMaxWeightFrac) + input_frac;
    const int bias_frac = clamp_int(q.bias_frac, acc_frac - kBiasAlignMaxShift, acc_frac);
    const std::int64_t bias = fx::saturating_shift_left(b, acc_frac - bias_frac);
    return fx::requantise_pre(acc + bias, acc_frac);
  }
  static constexpr int clamp_int(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }
  static act_t tanh(pre_t p) { return fx::tanh_q15(p); }
  static act_t sigmoid(pre_t p) { return fx::sigmoid_q15(p); }
  static pre_t add(pre_t a, pre_t b) { return fx::add_sat_i32(a, b); }
  static pre_t gate_mul(act_t r, pre_t g) { return fx::mul_q15_pre(r, g); }
  static act_t blend(act_t z, act_t n, act_t h) {
    const std::int64_t d = std::int64_t{h} - std::int64_t{n};
    const std::int64_t zd = fx::rounding_shift_right(std::int64_t{z} * d, fx::kActFrac);
    return fx::saturate_i16(std::int64_t{n} + zd);
  }
  // The output boundary: Q15.16 to float (int32 -> float rounds to nearest even, the
  // scaling by 2^-16 is exact: the same bits on every IEEE target).
  static float pre_to_float(pre_t p) { return static_cast<float>(p) * (1.0f / 65536.0f); }
  static float act_to_float(act_t a) { return static_cast<float>(a) * (1.0f / 32768.0f); }
};

}  // namespace pinpoint::flight

// Fixed-point primitives against exact arithmetic; activations against libm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "flight_accuracy.hpp"
#include "flight_reference.hpp"
#include "pinpoint/flight/activations.hpp"
#include "pinpoint/flight/activations_q15.hpp"
#include "pinpoint/flight/fixed_point.hpp"

namespace {

namespace fx = pinpoint::flight::fx;
namespace fl = pinpoint::flight;
using flight_test::Rng;

__extension__ typedef __int128 i128;  // GCC's 128-bit integer, for exact references

// Exact round-half-away-from-zero of v / 2^s with 128-bit integers.
std::int64_t exact_round_shift(std::int64_t v, int s) {
  if (s == 0) return v;
  const i128 d = static_cast<i128>(1) << s;
  const i128 a = v < 0 ? -static_cast<i128>(v) : static_cast<i128>(v);
  const i128 q = (2 * a + d) / (2 * d);  // floor(a / d + 1/2)
  return static_cast<std::int64_t>(v < 0 ? -q : q);
}

TEST(FlightFixedPoint, RoundingShiftRightIsRoundHalfAwayFromZero) {
  Rng rng(7);
  for (int s = 0; s <= 62; ++s) {
    for (int k = 0; k < 2000; ++k) {
      std::int64_t v = static_cast<std::int64_t>(rng.next());
      if (k % 3 == 0) v >>= rng.integer(0, 60);  // small magnitudes too
      ASSERT_EQ(fx::rounding_shift_right(v, s), exact_round_shift(v, s)) << "v=" << v << " s=" << s;
    }
    if (s > 0) {  // exact ties
      const std::int64_t half = std::int64_t{1} << (s - 1);
      EXPECT_EQ(fx::rounding_shift_right(half, s), 1) << s;
      EXPECT_EQ(fx::rounding_shift_right(-half, s), -1) << s;
      EXPECT_EQ(fx::rounding_shift_right(3 * half, s), s == 1 ? 2 : 2) << s;
    }
  }
  EXPECT_EQ(fx::rounding_shift_right(std::numeric_limits<std::int64_t>::max(), 1),
            exact_round_shift(std::numeric_limits<std::int64_t>::max(), 1));
  EXPECT_EQ(fx::rounding_shift_right(std::numeric_limits<std::int64_t>::min(), 1),
            exact_round_shift(std::numeric_limits<std::int64_t>::min(), 1));
}

TEST(FlightFixedPoint, SaturatingOperations) {
  EXPECT_EQ(fx::saturate_i16(40000), 32767);
  EXPECT_EQ(fx::saturate_i16(-40000), -32768);
  EXPECT_EQ(fx::saturate_i16(-123), -123);
  EXPECT_EQ(fx::saturate_i32(std::int64_t{1} << 40), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(fx::saturate_i32(-(std::int64_t{1} << 40)), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(fx::saturating_shift_left(std::int64_t{1} << 40, 30), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(fx::saturating_shift_left(-(std::int64_t{1} << 40), 30), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(fx::saturating_shift_left(-5, 3), -40);
  EXPECT_EQ(fx::add_sat_i32(2147483000, 2000), 2147483647);
  EXPECT_EQ(fx::requantise_pre(std::int64_t{3} << 30, 30), 3 << 16);
  EXPECT_EQ(fx::requantise_pre(std::int64_t{1} << 60, 20), 2147483647);
  EXPECT_EQ(fx::requantise_pre(-7, 10), fx::saturate_i32(exact_round_shift(-7 * 64, 0)));
}

TEST(FlightFixedPoint, Q15MultiplyMatchesExactRounding) {
  Rng rng(11);
  for (int k = 0; k < 200000; ++k) {
    const auto a = static_cast<std::int16_t>(rng.integer(-32768, 32767));
    const auto b = static_cast<std::int16_t>(rng.integer(-32768, 32767));
    const std::int64_t exact = exact_round_shift(std::int64_t{a} * b, 15);
    ASSERT_EQ(fx::sat_rounding_mul_q15(a, b), fx::saturate_i16(exact)) << a << " * " << b;
  }
  EXPECT_EQ(fx::sat_rounding_mul_q15(-32768, -32768), 32767);  // the one saturation
  EXPECT_EQ(fx::sat_rounding_mul_q15(16384, 1), 1);            // 0.5 LSB tie -> away
  EXPECT_EQ(fx::sat_rounding_mul_q15(-16384, 1), -1);
}

TEST(FlightFixedPoint, QuantisersRoundToNearestTiesAwayAndSaturate) {
  EXPECT_EQ(fx::quantise_i16(0.5 / 4096.0, 12), 1);
  EXPECT_EQ(fx::quantise_i16(-0.5 / 4096.0, 12), -1);
  EXPECT_EQ(fx::quantise_i16(0.49 / 4096.0, 12), 0);
  EXPECT_EQ(fx::quantise_i16(100.0, 12), 32767);
  EXPECT_EQ(fx::quantise_i16(-100.0, 12), -32767);
  EXPECT_EQ(fx::quantise_i16(std::nan(""), 12), 0);
  EXPECT_EQ(fx::quantise_i32(1.0, 30), 1 << 30);
  Rng rng(5);
  for (int k = 0; k < 100000; ++k) {
    const float v = static_cast<float>(rng.uniform(-17.0, 17.0));  // past the Q4.11 range too
    const double exact = static_cast<double>(v) * 2048.0;
    const double r = exact >= 0 ? std::floor(exact + 0.5) : -std::floor(-exact + 0.5);
    const double clamped = r > 32767 ? 32767 : (r < -32768 ? -32768 : r);
    ASSERT_EQ(fx::quantise_input(v), static_cast<std::int16_t>(clamped)) << v;
  }
  EXPECT_EQ(fx::quantise_input(std::numeric_limits<float>::infinity()), 32767);
  EXPECT_EQ(fx::quantise_input(-std::numeric_limits<float>::infinity()), -32768);
  EXPECT_EQ(fx::quantise_input(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(fx::quantise_input(1.5f / 2048.0f), 2);
  EXPECT_EQ(fx::quantise_input(-1.5f / 2048.0f), -2);
  EXPECT_EQ(fx::quantise_input(10.0f), 20480);  // a trained image input (|u| ~ 10) fits
}

TEST(FlightFixedPoint, ChooseFracIsTheLargestThatFits) {
  EXPECT_EQ(fx::choose_frac(0.9, 32767, 30), 15);
  EXPECT_EQ(fx::choose_frac(1.0, 32767, 30), 14);
  EXPECT_EQ(fx::choose_frac(0.1, 32767, 30), 18);
  EXPECT_EQ(fx::choose_frac(0.0, 32767, 30), 30);
  for (double m : {0.001, 0.3, 2.5, 100.0}) {
    const int f = fx::choose_frac(m, 32767, 30);
    EXPECT_LT(m * fx::pow2(f), 32767.0);
    if (f < 30) {
      EXPECT_GE(m * fx::pow2(f + 1) + 0.5, 32767.0);
    }
  }
}

TEST(FlightActivations, TanhF32IsAccurateBoundedAndOdd) {
  for (int i = -200000; i <= 200000; ++i) {
    const float x = static_cast<float>(i) * 1.0e-4f;  // [-20, 20]
    const float y = fl::tanh_f32(x);
    ASSERT_LE(std::fabs(y), 1.0f);
    ASSERT_EQ(fl::tanh_f32(-x), -y);
  }
  // Its accuracy: test_flight_icd measures it against the figure docs/icd.md states.
  EXPECT_EQ(fl::tanh_f32(1.0e-5f), 1.0e-5f);
  EXPECT_EQ(fl::tanh_f32(50.0f), 1.0f);
  EXPECT_EQ(fl::tanh_f32(-50.0f), -1.0f);
}

TEST(FlightActivations, TanhTableIsMonotoneAndFromTanhF32) {
  for (std::size_t i = 0; i + 1 < fx::kTanhTable.size(); ++i) {
    ASSERT_LE(fx::kTanhTable[i], fx::kTanhTable[i + 1]) << i;
    const double expect = std::round(double{fl::tanh_f32(static_cast<float>(i) / 32.0f)} * 32768.0);
    ASSERT_EQ(fx::kTanhTable[i], static_cast<std::int16_t>(std::fmin(expect, 32767.0))) << i;
  }
  EXPECT_EQ(fx::kTanhTable[0], 0);
}

TEST(FlightActivations, Q15TanhAndSigmoidWithinBudget) {
  const flight_test::Q15ActivationErrors e = flight_test::q15_activation_errors();
  std::printf("tanh_q15 max error %d LSB, sigmoid_q15 max error %d LSB (Q0.15)\n", e.tanh_lsb, e.sigmoid_lsb);
  EXPECT_TRUE(e.odd);
  EXPECT_LE(e.tanh_lsb, fx::kTanhQ15MaxErrorLsb);
  EXPECT_LE(e.sigmoid_lsb, fx::kTanhQ15MaxErrorLsb);
  EXPECT_EQ(fx::tanh_q15(std::numeric_limits<std::int32_t>::max()), 32767);
  EXPECT_EQ(fx::tanh_q15(std::numeric_limits<std::int32_t>::min()), -32767);
  EXPECT_EQ(fx::sigmoid_q15(std::numeric_limits<std::int32_t>::min()), 1);  // tanh floor -32767
  EXPECT_EQ(fx::sigmoid_q15(std::numeric_limits<std::int32_t>::max()), 32767);
  EXPECT_EQ(fx::sigmoid_q15(0), 16384);
}

TEST(FlightFixedPoint, Pow2IsExactAndBoundedAt62) {
  EXPECT_EQ(fx::pow2(0), 1.0);
  EXPECT_EQ(fx::pow2(-3), 1.0);  // no negative exponents: the loop does not run
  EXPECT_EQ(fx::pow2(30), 1073741824.0);
  EXPECT_EQ(fx::pow2(62), 4611686018427387904.0);
  EXPECT_EQ(fx::pow2(70), fx::pow2(62));  // the bounded loop stops at 2^62
}

}  // namespace

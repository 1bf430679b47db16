// Layer kernels: float against the double reference (relative tolerance), fixed point bit
// for bit against the plain integer reference (first mismatching index printed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "flight_reference.hpp"
#include "pinpoint/flight/kernels.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace fx = pinpoint::flight::fx;
using flight_test::Rng;

// Float32 kernels: |y - y_ref| <= kTol * max(1, |y_ref|) per output (tanh outputs are
// bounded by 1, so this is an absolute tolerance of 1e-5 on them, a few hundred ulp).
constexpr double kTol = 1.0e-5;

template <class S>
std::vector<float> padded(const std::vector<float>& flat) {
  std::vector<float> p(static_cast<std::size_t>(S::kPaddedInSize), 0.0f);
  for (int c = 0; c < S::kInC; ++c)
    for (int y = 0; y < S::kInH; ++y)
      for (int x = 0; x < S::kInW; ++x)
        p[static_cast<std::size_t>(c * S::kPaddedInPlane + (y + 1) * S::kPaddedInW + x + 1)] =
            flat[static_cast<std::size_t>((c * S::kInH + y) * S::kInW + x)];
  return p;
}

template <class S>
std::vector<std::int16_t> padded_q(const std::vector<std::int16_t>& flat) {
  std::vector<std::int16_t> p(static_cast<std::size_t>(S::kPaddedInSize), 0);
  for (int c = 0; c < S::kInC; ++c)
    for (int y = 0; y < S::kInH; ++y)
      for (int x = 0; x < S::kInW; ++x)
        p[static_cast<std::size_t>(c * S::kPaddedInPlane + (y + 1) * S::kPaddedInW + x + 1)] =
            flat[static_cast<std::size_t>((c * S::kInH + y) * S::kInW + x)];
  return p;
}

template <class S, class LayerF, class LayerQ>
void check_conv(const LayerF& lf, const LayerQ& lq, int input_frac, double in_range, std::uint64_t seed) {
  Rng rng(seed);
  const int n_in = S::kInC * S::kInH * S::kInW;
  for (int trial = 0; trial < 20; ++trial) {
    // Float: inputs on the float grid, reference on the same values.
    std::vector<float> xf(static_cast<std::size_t>(n_in));
    std::vector<double> xd(xf.size());
    std::vector<std::int16_t> xq(xf.size());
    for (std::size_t i = 0; i < xf.size(); ++i) {
      xf[i] = static_cast<float>(rng.uniform(-in_range, in_range));
      xd[i] = xf[i];
      xq[i] = static_cast<std::int16_t>(rng.integer(-32768, 32767));
    }
    std::vector<float> pf = padded<S>(xf);
    std::vector<float> out(static_cast<std::size_t>(S::kOutSize));
    std::vector<float> acc(static_cast<std::size_t>(fl::conv3x3_scratch_size<S>()));
    fl::conv3x3_tanh<S, fl::ArithF32, false>(lf, 0, pf.data(), out.data(), acc.data());
    const std::vector<double> ref =
        flight_test::ref::conv3x3_tanh(lf, xd, S::kInC, S::kInH, S::kInW, S::kOutC, S::kStride);
    ASSERT_EQ(ref.size(), out.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      ASSERT_NEAR(out[i], ref[i], kTol * std::fmax(1.0, std::fabs(ref[i]))) << "index " << i;
    }
    // Fixed: bit exact, both output layouts.
    std::vector<std::int16_t> pq = padded_q<S>(xq);
    std::vector<std::int16_t> outq(static_cast<std::size_t>(S::kOutSize));
    std::vector<std::int64_t> accq(static_cast<std::size_t>(fl::conv3x3_scratch_size<S>()));
    fl::conv3x3_tanh<S, fl::ArithQ15, false>(lq, input_frac, pq.data(), outq.data(), accq.data());
    const std::vector<std::int16_t> refq =
        flight_test::refq::conv3x3_tanh(lq, input_frac, xq, S::kInC, S::kInH, S::kInW, S::kOutC, S::kStride);
    const long bad = flight_test::first_mismatch(outq.data(), refq.data(), static_cast<long>(outq.size()));
    ASSERT_EQ(bad, -1) << "first mismatch at " << bad << ": " << outq[static_cast<std::size_t>(bad)] << " vs "
                       << refq[static_cast<std::size_t>(bad)];
    std::vector<std::int16_t> outp(static_cast<std::size_t>(S::kPaddedOutSize), 0);
    fl::conv3x3_tanh<S, fl::ArithQ15, true>(lq, input_frac, pq.data(), outp.data(), accq.data());
    for (int c = 0; c < S::kOutC; ++c)
      for (int y = 0; y < S::kOutH + 2; ++y)
        for (int x = 0; x < S::kOutW + 2; ++x) {
          const bool border = y == 0 || x == 0 || y == S::kOutH + 1 || x == S::kOutW + 1;
          const std::int16_t v = outp[static_cast<std::size_t>(c * S::kPaddedOutPlane + y * S::kPaddedOutW + x)];
          const std::int16_t e =
              border ? std::int16_t{0} : refq[static_cast<std::size_t>((c * S::kOutH + y - 1) * S::kOutW + x - 1)];
          ASSERT_EQ(v, e) << "padded output c " << c << " y " << y << " x " << x;
        }
  }
}

class FlightKernels : public ::testing::Test {
 protected:
  void SetUp() override {
    f_ = flight_test::random_blob(42, 2.0);  // gain 2: exercise saturating tanh too
    q_ = flight_test::quantised(*f_);
  }
  std::unique_ptr<fl::WeightBlobF32> f_;
  std::unique_ptr<fl::WeightBlobQ15> q_;
};

TEST_F(FlightKernels, Conv1) { check_conv<fl::Conv1>(f_->conv1, q_->conv1, fx::kInputFrac, 3.0, 1); }
TEST_F(FlightKernels, Conv2Stride2) { check_conv<fl::Conv2>(f_->conv2, q_->conv2, fx::kActFrac, 1.0, 2); }
TEST_F(FlightKernels, Conv3) { check_conv<fl::Conv3>(f_->conv3, q_->conv3, fx::kActFrac, 1.0, 3); }
TEST_F(FlightKernels, Conv4Stride2) { check_conv<fl::Conv4>(f_->conv4, q_->conv4, fx::kActFrac, 1.0, 4); }

template <class S, class LayerF, class LayerQ>
void check_fc(const LayerF& lf, const LayerQ& lq, int input_frac, std::uint64_t seed) {
  Rng rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<float> xf(S::kIn);
    std::vector<double> xd(S::kIn);
    std::vector<std::int16_t> xq(S::kIn);
    for (int i = 0; i < S::kIn; ++i) {
      xf[static_cast<std::size_t>(i)] = static_cast<float>(rng.uniform(-1.0, 1.0));
      xd[static_cast<std::size_t>(i)] = xf[static_cast<std::size_t>(i)];
      xq[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(rng.integer(-32768, 32767));
    }
    float pre[S::kOut];
    float act[S::kOut];
    fl::fc_pre<S, fl::ArithF32>(lf, 0, xf.data(), pre);
    fl::fc_tanh<S, fl::ArithF32>(lf, 0, xf.data(), act);
    const std::vector<double> ref = flight_test::ref::linear(lf, xd, S::kIn, S::kOut);
    for (int o = 0; o < S::kOut; ++o) {
      const double r = ref[static_cast<std::size_t>(o)];
      ASSERT_NEAR(pre[o], r, kTol * std::fmax(1.0, std::fabs(r))) << o;
      ASSERT_NEAR(act[o], std::tanh(r), kTol) << o;
    }
    std::int32_t preq[S::kOut];
    std::int16_t actq[S::kOut];
    fl::fc_pre<S, fl::ArithQ15>(lq, input_frac, xq.data(), preq);
    fl::fc_tanh<S, fl::ArithQ15>(lq, input_frac, xq.data(), actq);
    const std::vector<std::int32_t> refq = flight_test::refq::linear(lq, input_frac, xq, S::kIn, S::kOut);
    const long bad = flight_test::first_mismatch(preq, refq.data(), S::kOut);
    ASSERT_EQ(bad, -1) << "first mismatch at " << bad;
    for (int o = 0; o < S::kOut; ++o) {
      ASSERT_EQ(actq[o], fx::tanh_q15(refq[static_cast<std::size_t>(o)])) << "index " << o;
    }
  }
}

TEST_F(FlightKernels, VectorBranch) { check_fc<fl::VecFc>(f_->vec, q_->vec, fx::kInputFrac, 5); }
TEST_F(FlightKernels, Fc1) { check_fc<fl::Fc1>(f_->fc1, q_->fc1, fx::kActFrac, 6); }
TEST_F(FlightKernels, Fc2) { check_fc<fl::Fc2>(f_->fc2, q_->fc2, fx::kActFrac, 7); }
TEST_F(FlightKernels, Fc3) { check_fc<fl::Fc3>(f_->fc3, q_->fc3, fx::kActFrac, 8); }

TEST(FlightKernelBudgets, AccumulatorProofsHoldAndFailBeyond) {
  static_assert(fl::accumulator_fits_i64<fl::Gru::kIn>(), "GRU fan-in");
  EXPECT_TRUE(fl::accumulator_fits_i64<1000000>());
  EXPECT_FALSE(fl::accumulator_fits_i64<0>());
}

}  // namespace

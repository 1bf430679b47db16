// Weight blob: the committed header, the quantiser's contract, init()'s validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include "flight_reference.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/weights.hpp"
#include "generated/random_seed1.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace fx = pinpoint::flight::fx;
namespace gen = pinpoint::flight::generated::random_seed1;

static_assert(gen::kFormatVersion == fl::kWeightFormatVersion, "header version");
static_assert(fl::same_shape(gen::kShape, fl::kShape), "header shape");

TEST(FlightWeights, CommittedHeaderValidatesAndHashesMatch) {
  EXPECT_EQ(fl::validate_blob(gen::kWeightsF32), fl::InitStatus::kOk);
  EXPECT_EQ(fl::validate_blob(gen::kWeightsQ15), fl::InitStatus::kOk);
  EXPECT_EQ(fl::blob_hash(gen::kWeightsF32), gen::kWeightsF32.content_hash);
  // The header's fixed set is the quantisation of its float set, bit for bit.
  auto q = flight_test::quantised(gen::kWeightsF32);
  EXPECT_EQ(q->content_hash, gen::kWeightsQ15.content_hash);
  EXPECT_EQ(std::memcmp(q.get(), &gen::kWeightsQ15, sizeof(fl::WeightBlobQ15)), 0);
}

TEST(FlightWeights, QuantiserIsWithinHalfAnLsbAndUsesValidExponents) {
  auto f = flight_test::random_blob(3, 3.0);
  auto q = flight_test::quantised(*f);
  ASSERT_EQ(fl::validate_blob(*q), fl::InitStatus::kOk);
  auto check = [](const auto& lf, const auto& lq, int in_frac) {
    EXPECT_GE(lq.q.weight_frac, fx::kMinWeightFrac);
    EXPECT_LE(lq.q.weight_frac, fx::kMaxWeightFrac);
    EXPECT_LE(lq.q.bias_frac, lq.q.weight_frac + in_frac);
    const double lsb_w = 1.0 / fx::pow2(lq.q.weight_frac);
    const double lsb_b = 1.0 / fx::pow2(lq.q.bias_frac);
    for (int i = 0; i < lf.kWeights; ++i) {
      ASSERT_LE(std::fabs(lq.weight[i] * lsb_w - lf.weight[i]), 0.5 * lsb_w) << i;
    }
    for (int i = 0; i < lf.kBiases; ++i) {
      ASSERT_LE(std::fabs(lq.bias[i] * lsb_b - lf.bias[i]), 0.5 * lsb_b) << i;
    }
  };
  check(f->conv1, q->conv1, fl::in_frac::kConv1);
  check(f->conv4, q->conv4, fl::in_frac::kHidden);
  check(f->vec, q->vec, fl::in_frac::kVec);
  check(f->gru_ih, q->gru_ih, fl::in_frac::kHidden);
  check(f->gru_hh, q->gru_hh, fl::in_frac::kHidden);
  check(f->fc3, q->fc3, fl::in_frac::kHidden);
}

class FlightInit : public ::testing::Test {
 protected:
  void SetUp() override {
    f_ = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
    q_ = std::make_unique<fl::WeightBlobQ15>(gen::kWeightsQ15);
    gf_ = std::make_unique<fl::GuidanceF32>();
    gq_ = std::make_unique<fl::GuidanceQ15>();
  }
  fl::InitStatus init_f() { return fl::init(*gf_, fl::FlightConfig{}, *f_); }
  fl::InitStatus init_q() { return fl::init(*gq_, fl::FlightConfig{}, *q_); }
  std::unique_ptr<fl::WeightBlobF32> f_;
  std::unique_ptr<fl::WeightBlobQ15> q_;
  std::unique_ptr<fl::GuidanceF32> gf_;
  std::unique_ptr<fl::GuidanceQ15> gq_;
};

TEST_F(FlightInit, AcceptsTheCommittedWeights) {
  EXPECT_EQ(init_f(), fl::InitStatus::kOk);
  EXPECT_EQ(init_q(), fl::InitStatus::kOk);
  EXPECT_TRUE(gf_->initialised);
}

TEST_F(FlightInit, RejectsAnotherFormatVersion) {
  f_->format_version = fl::kWeightFormatVersion + 1;
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobVersion);
  EXPECT_FALSE(gf_->initialised);
}

TEST_F(FlightInit, RejectsAnotherArithmetic) {
  q_->arithmetic = static_cast<std::uint32_t>(fl::Arithmetic::kF32);
  EXPECT_EQ(init_q(), fl::InitStatus::kBlobArithmetic);
}

TEST_F(FlightInit, RejectsAnotherShape) {
  f_->shape.gru_hidden = 64;
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobShape);
  q_->shape.conv_channels[2] = 16;
  EXPECT_EQ(init_q(), fl::InitStatus::kBlobShape);
}

TEST_F(FlightInit, RejectsBadNormalisation) {
  f_->norm.image_scale = 0.0f;
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobNormalisation);
  f_->norm.image_scale = 4.0f;
  f_->norm.altitude_offset = std::nanf("");
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobNormalisation);
}

TEST_F(FlightInit, RejectsExponentsOutOfRange) {
  q_->fc2.q.weight_frac = 31;
  EXPECT_EQ(init_q(), fl::InitStatus::kBlobExponent);
  q_->fc2.q.weight_frac = gen::kWeightsQ15.fc2.q.weight_frac;
  q_->gru_hh.q.bias_frac = q_->gru_hh.q.weight_frac + fx::kActFrac + 1;  // above acc_frac
  EXPECT_EQ(init_q(), fl::InitStatus::kBlobExponent);
  q_->gru_hh.q.bias_frac = q_->gru_hh.q.weight_frac + fx::kActFrac - 31;  // bias over 2^61
  EXPECT_EQ(init_q(), fl::InitStatus::kBlobExponent);
  f_->conv1.q.weight_frac = 3;  // float blobs carry no exponents
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobExponent);
}

TEST_F(FlightInit, RejectsNonFiniteFloatWeights) {
  f_->gru_ih.weight[1000] = INFINITY;
  fl::finalise_blob(*f_);  // even with a matching hash
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobNonFinite);
}

TEST_F(FlightInit, RejectsAHashMismatch) {
  q_->gru_ih.weight[5] = static_cast<std::int16_t>(q_->gru_ih.weight[5] ^ 1);
  EXPECT_EQ(init_q(), fl::InitStatus::kBlobHash);
  f_->fc3.bias[2] = std::nextafter(f_->fc3.bias[2], 1.0f);
  EXPECT_EQ(init_f(), fl::InitStatus::kBlobHash);
}

TEST_F(FlightInit, RejectsABadConfig) {
  fl::FlightConfig c;
  c.tmax_n = -1.0f;
  EXPECT_EQ(fl::init(*gf_, c, *f_), fl::InitStatus::kConfig);
  c = fl::FlightConfig{};
  c.fallback_thrust_up_n = 7000.0f;  // above tmax
  EXPECT_EQ(fl::init(*gf_, c, *f_), fl::InitStatus::kConfig);
  c = fl::FlightConfig{};
  c.period_tolerance_us = c.period_us;
  EXPECT_EQ(fl::init(*gq_, c, *q_), fl::InitStatus::kConfig);
}

}  // namespace

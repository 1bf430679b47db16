// Weight blob: the committed header, the quantiser's contract, init()'s validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <set>
#include <string>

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

TEST(FlightStatus, EveryInitStatusHasItsOwnText) {
  std::set<std::string> seen;
  for (std::uint32_t s = 0; s <= static_cast<std::uint32_t>(fl::InitStatus::kBlobEstimate); ++s) {
    const std::string text = fl::to_string(static_cast<fl::InitStatus>(s));
    EXPECT_NE(text, "unknown init status") << s;
    EXPECT_TRUE(seen.insert(text).second) << s << ": " << text;
  }
  EXPECT_STREQ(fl::to_string(fl::InitStatus::kOk), "accepted");
  EXPECT_STREQ(fl::to_string(static_cast<fl::InitStatus>(99u)), "unknown init status");
}

TEST(FlightShape, EveryFieldOfTheSignatureCounts) {
  const fl::ShapeSignature good = fl::kShape;
  EXPECT_TRUE(fl::same_shape(good, fl::kShape));
  std::int32_t fl::ShapeSignature::*const scalars[] = {
      &fl::ShapeSignature::image_size, &fl::ShapeSignature::vector_inputs, &fl::ShapeSignature::vector_features,
      &fl::ShapeSignature::gru_inputs, &fl::ShapeSignature::gru_hidden};
  for (auto field : scalars) {
    fl::ShapeSignature b = good;
    b.*field += 1;
    EXPECT_FALSE(fl::same_shape(b, fl::kShape));
  }
  for (int i = 0; i < 4; ++i) {
    fl::ShapeSignature b = good;
    b.conv_channels[i] += 1;
    EXPECT_FALSE(fl::same_shape(b, fl::kShape)) << i;
  }
  for (int i = 0; i < 3; ++i) {
    fl::ShapeSignature b = good;
    b.fc[i] += 1;
    EXPECT_FALSE(fl::same_shape(b, fl::kShape)) << i;
  }
}

// Each normalisation value alone not finite, below and above its window, in both
// arithmetics; then an unknown frame normalisation; a terminal scale of 0 (the input off)
// is valid.
template <class Blob>
void expect_every_norm_value_checked(const Blob& good) {
  struct Field {
    float fl::Normalisation::*value;
    bool scale;
  };
  const Field fields[] = {{&fl::Normalisation::image_offset, false},    {&fl::Normalisation::image_scale, true},
                          {&fl::Normalisation::altitude_offset, false}, {&fl::Normalisation::altitude_scale, true},
                          {&fl::Normalisation::vz_offset, false},       {&fl::Normalisation::vz_scale, true},
                          {&fl::Normalisation::terminal_offset, false}, {&fl::Normalisation::terminal_scale, true}};
  ASSERT_EQ(fl::validate_blob(good), fl::InitStatus::kOk);
  auto b = std::make_unique<Blob>(good);
  for (const Field& f : fields) {
    for (const float v : {std::nanf(""), f.scale ? 1.0e-7f : -2.0e6f, 2.0e6f}) {
      b->norm = good.norm;
      b->norm.*f.value = v;
      EXPECT_EQ(fl::validate_blob(*b), fl::InitStatus::kBlobNormalisation) << v;
    }
  }
  b->norm = good.norm;
  b->norm.frame_norm = 7u;
  EXPECT_EQ(fl::validate_blob(*b), fl::InitStatus::kBlobNormalisation);
  b->norm = good.norm;
  b->norm.terminal_scale = 0.0f;
  b->content_hash = fl::blob_hash(*b);
  EXPECT_EQ(fl::validate_blob(*b), fl::InitStatus::kOk);
}

TEST(FlightWeights, EveryNormalisationValueIsChecked) {
  expect_every_norm_value_checked(gen::kWeightsF32);
  expect_every_norm_value_checked(gen::kWeightsQ15);
}

TEST(FlightWeights, AFloatBlobMustSayFloat) {
  auto f = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  f->arithmetic = static_cast<std::uint32_t>(fl::Arithmetic::kQ15);
  EXPECT_EQ(fl::validate_blob(*f), fl::InitStatus::kBlobArithmetic);
}

// Applies f(layer, input_frac) to the k-th layer of b (declaration order).
template <class Blob, class F>
void on_layer(Blob& b, int k, F&& f) {
  int i = 0;
  fl::for_each_layer(b, [&](const char*, auto& layer, int input_frac) {
    if (i++ == k) {
      f(layer, input_frac);
    }
  });
}

TEST(FlightWeights, EveryFloatLayerIsCheckedForExponentsAndFiniteValues) {
  auto b = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  for (int k = 0; k < 10; ++k) {
    const auto expect = [&](auto change, fl::InitStatus want) {
      *b = gen::kWeightsF32;
      on_layer(*b, k, change);
      EXPECT_EQ(fl::validate_blob(*b), want) << "layer " << k;
    };
    expect([](auto& l, int) { l.q.weight_frac = 1; }, fl::InitStatus::kBlobExponent);
    expect([](auto& l, int) { l.q.bias_frac = 1; }, fl::InitStatus::kBlobExponent);
    expect([](auto& l, int) { l.weight[l.kWeights - 1] = INFINITY; }, fl::InitStatus::kBlobNonFinite);
    expect([](auto& l, int) { l.bias[0] = std::nanf(""); }, fl::InitStatus::kBlobNonFinite);
    // Both faults: the exponent is reported (the first check).
    expect(
        [](auto& l, int) {
          l.q.weight_frac = 2;
          l.weight[0] = -INFINITY;
        },
        fl::InitStatus::kBlobExponent);
  }
}

TEST(FlightWeights, EveryFixedPointLayerIsCheckedForItsExponentWindow) {
  auto b = std::make_unique<fl::WeightBlobQ15>(gen::kWeightsQ15);
  for (int k = 0; k < 10; ++k) {
    const auto expect_refused = [&](auto change) {
      *b = gen::kWeightsQ15;
      on_layer(*b, k, change);
      EXPECT_EQ(fl::validate_blob(*b), fl::InitStatus::kBlobExponent) << "layer " << k;
    };
    expect_refused([](auto& l, int) { l.q.weight_frac = fx::kMinWeightFrac - 1; });
    expect_refused([](auto& l, int) { l.q.weight_frac = fx::kMaxWeightFrac + 1; });
    expect_refused([](auto& l, int) { l.q.bias_frac = fx::kMinBiasFrac - 1; });
    expect_refused([](auto& l, int in) { l.q.bias_frac = l.q.weight_frac + in + 1; });
    expect_refused([](auto& l, int in) {  // below the alignment window (wf at its top, so bf >= 0)
      l.q.weight_frac = fx::kMaxWeightFrac;
      l.q.bias_frac = fx::kMaxWeightFrac + in - fl::kBiasAlignMaxShift - 1;
    });
  }
}

// A bias too large for the alignment window below acc_frac: the quantiser takes the
// window's lowest exponent (acc_frac - 30), saturates the bias, and init accepts the blob.
TEST(FlightWeights, QuantiserClampsTheBiasExponentToTheAlignmentWindow) {
  auto f = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  auto q = std::make_unique<fl::WeightBlobQ15>();
  for (int k = 0; k < 10; ++k) {
    *f = gen::kWeightsF32;
    int input_frac = -1;
    on_layer(*f, k, [&](auto& l, int in) {
      for (int i = 0; i < l.kWeights; ++i) {
        l.weight[i] = 1.0e-6f;  // weight_frac at its top (30)
      }
      l.bias[0] = 1.0e8f;
      input_frac = in;
    });
    fl::quantise_blob(*f, *q);
    on_layer(*q, k, [&](auto& l, int) {
      EXPECT_EQ(l.q.weight_frac, fx::kMaxWeightFrac) << k;
      EXPECT_EQ(l.q.bias_frac, fx::kMaxWeightFrac + input_frac - fl::kBiasAlignMaxShift) << k;
      EXPECT_EQ(l.bias[0], 2147483647) << k;
    });
    EXPECT_EQ(fl::validate_blob(*q), fl::InitStatus::kOk) << k;
  }
}

}  // namespace

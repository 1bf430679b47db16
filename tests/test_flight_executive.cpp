// The executive: every input fault, the safe response (hold, then fallback), recovery,
// reset, telemetry; typed over both arithmetics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

#include "flight_reference.hpp"
#include "pinpoint/flight/crc32.hpp"
#include "pinpoint/flight/executive.hpp"
#include "generated/random_seed1.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace gen = pinpoint::flight::generated::random_seed1;
using flight_test::Rng;

template <class A>
const typename A::Blob& committed();
template <>
const fl::WeightBlobF32& committed<fl::ArithF32>() {
  return gen::kWeightsF32;
}
template <>
const fl::WeightBlobQ15& committed<fl::ArithQ15>() {
  return gen::kWeightsQ15;
}

constexpr fl::TimeUs kPeriod = 200000;

template <class A>
class FlightExecutive : public ::testing::Test {
 protected:
  void SetUp() override {
    blob_ = std::make_unique<typename A::Blob>(committed<A>());
    g_ = std::make_unique<fl::FlightGuidance<A>>();
    ASSERT_EQ(fl::init(*g_, cfg_, *blob_), fl::InitStatus::kOk);
    fl::reset(*g_);
  }
  // A clean input for step k: textured frame taken 15 ms before the call.
  void clean(int k) {
    Rng rng(static_cast<std::uint64_t>(k) + 1000);
    flight_test::random_image(rng, frame_.pixels);
    t_ = static_cast<fl::TimeUs>(k) * kPeriod;
    frame_.t_us = t_ - 15000;
    const float sun[3] = {0.3f, -0.5f, 0.8124f};  // elevation 54 deg
    std::memcpy(frame_.sun_dir, sun, sizeof sun);
    alt_ = fl::FlightAltimeterSample{2000.0f - 10.0f * static_cast<float>(k), -20.0f, true};
  }
  fl::StepOutput run(int k) {
    clean(k);
    return fl::step(*g_, &frame_, alt_, t_);
  }
  fl::StepOutput again() { return fl::step(*g_, &frame_, alt_, t_); }
  std::uint32_t faults(const fl::StepOutput& o) { return o.status & fl::kFaultMask; }
  void expect_hold(const fl::StepOutput& o, const fl::StepOutput& last_valid) {
    EXPECT_NE(o.status & fl::kStatusHold, 0u);
    EXPECT_EQ(o.status & fl::kStatusInferred, 0u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(o.thrust_n[i], last_valid.thrust_n[i]) << i;
  }
  void expect_fallback(const fl::StepOutput& o) {
    EXPECT_NE(o.status & fl::kStatusFallback, 0u);
    EXPECT_EQ(o.thrust_n[0], 0.0f);
    EXPECT_EQ(o.thrust_n[1], 0.0f);
    EXPECT_EQ(o.thrust_n[2], cfg_.fallback_thrust_up_n);
  }
  // Step k with a fault injected by f(); checks the bit, the hold and the frozen state.
  template <class F>
  void expect_fault(std::uint32_t bit, F&& inject) {
    const fl::StepOutput valid = run(0);
    ASSERT_EQ(valid.status & fl::kStatusInferred, fl::kStatusInferred);
    typename A::act_t h_before[fl::kGruHidden];
    std::memcpy(h_before, g_->policy.h, sizeof h_before);
    clean(1);
    inject();
    const fl::StepOutput o = again();
    EXPECT_NE(o.status & bit, 0u) << std::hex << o.status;
    expect_hold(o, valid);
    EXPECT_EQ(std::memcmp(h_before, g_->policy.h, sizeof h_before), 0)
        << "a faulted step must not advance the hidden state";
    int b = 0;
    while ((1u << b) != bit) ++b;
    EXPECT_EQ(g_->telemetry.fault_counts[b], 1u);
    EXPECT_EQ(g_->telemetry.holds, 1u);
  }

  fl::FlightConfig cfg_;
  std::unique_ptr<typename A::Blob> blob_;
  std::unique_ptr<fl::FlightGuidance<A>> g_;
  fl::FlightCameraFrame frame_{};
  fl::FlightAltimeterSample alt_{};
  fl::TimeUs t_ = 0;
};

using Arithmetics = ::testing::Types<fl::ArithF32, fl::ArithQ15>;
TYPED_TEST_SUITE(FlightExecutive, Arithmetics);

TYPED_TEST(FlightExecutive, NominalStepsInferWithinTheThrustCeiling) {
  for (int k = 0; k < 30; ++k) {
    const fl::StepOutput o = this->run(k);
    ASSERT_EQ(this->faults(o), 0u) << k;
    ASSERT_NE(o.status & fl::kStatusInferred, 0u);
    const double n = std::sqrt(double{o.thrust_n[0]} * o.thrust_n[0] + double{o.thrust_n[1]} * o.thrust_n[1] +
                               double{o.thrust_n[2]} * o.thrust_n[2]);
    ASSERT_LE(n, this->cfg_.tmax_n);
  }
  EXPECT_EQ(this->g_->telemetry.steps, 30u);
  EXPECT_EQ(this->g_->telemetry.inferences, 30u);
}

TYPED_TEST(FlightExecutive, NanAltitude) {
  this->expect_fault(fl::kFaultAltNonFinite, [this] { this->alt_.altitude_m = std::nanf(""); });
}
TYPED_TEST(FlightExecutive, InfiniteVerticalVelocity) {
  this->expect_fault(fl::kFaultAltNonFinite, [this] { this->alt_.vertical_velocity_mps = -INFINITY; });
}
TYPED_TEST(FlightExecutive, AltitudeOutOfRange) {
  this->expect_fault(fl::kFaultAltRange, [this] { this->alt_.altitude_m = 20000.0f; });
}
TYPED_TEST(FlightExecutive, VerticalVelocityOutOfRange) {
  this->expect_fault(fl::kFaultAltRange, [this] { this->alt_.vertical_velocity_mps = 500.0f; });
}
TYPED_TEST(FlightExecutive, AltimeterFlaggedInvalid) {
  this->expect_fault(fl::kFaultAltInvalid, [this] { this->alt_.valid = false; });
}
TYPED_TEST(FlightExecutive, MissingFrame) {
  const fl::StepOutput valid = this->run(0);
  this->clean(1);
  const fl::StepOutput o = fl::step(*this->g_, nullptr, this->alt_, this->t_);
  EXPECT_NE(o.status & fl::kFaultFrameMissing, 0u);
  this->expect_hold(o, valid);
}
TYPED_TEST(FlightExecutive, RepeatedFrameTimeStamp) {
  this->expect_fault(fl::kFaultFrameRepeated, [this] { this->frame_.t_us -= kPeriod; });
}
TYPED_TEST(FlightExecutive, StaleFrame) {
  this->expect_fault(fl::kFaultFrameStale, [this] { this->frame_.t_us = this->t_ - 150000; });
}
TYPED_TEST(FlightExecutive, FrameFromTheFuture) {
  this->expect_fault(fl::kFaultFrameStale, [this] { this->frame_.t_us = this->t_ + 1; });
}
TYPED_TEST(FlightExecutive, FrameOlderThanTheLastAccepted) {
  this->cfg_.max_frame_age_us = 10 * kPeriod;
  ASSERT_EQ(fl::init(*this->g_, this->cfg_, *this->blob_), fl::InitStatus::kOk);
  this->expect_fault(fl::kFaultFrameStale, [this] { this->frame_.t_us = -kPeriod; });
}
// Time stamps at the int64 ends are faults, never arithmetic overflow (ctest
// flight_tests_sanitizers runs this under UBSan, where an overflow aborts).
TYPED_TEST(FlightExecutive, FrameStampedAtTheInt64EndsIsStale) {
  this->expect_fault(fl::kFaultFrameStale, [this] { this->frame_.t_us = std::numeric_limits<fl::TimeUs>::min(); });
}
TYPED_TEST(FlightExecutive, CallAtTheInt64EndIsOffRate) {
  this->expect_fault(fl::kFaultOffRate, [this] {
    this->t_ = std::numeric_limits<fl::TimeUs>::max();
    this->frame_.t_us = this->t_ - 15000;
  });
}
TYPED_TEST(FlightExecutive, FirstCallAtTheInt64EndsThenAFullPeriodLater) {
  this->clean(0);
  this->t_ = std::numeric_limits<fl::TimeUs>::min();
  this->frame_.t_us = this->t_;
  const fl::StepOutput first = this->again();
  EXPECT_EQ(this->faults(first), 0u);
  this->t_ += kPeriod;
  this->frame_.t_us = this->t_ - 15000;
  EXPECT_EQ(this->faults(this->again()), 0u);
}

TYPED_TEST(FlightExecutive, BlankFrame) {
  this->expect_fault(fl::kFaultFrameBlank, [this] {
    for (float& p : this->frame_.pixels) p = 0.0f;
  });
}
TYPED_TEST(FlightExecutive, LowContrastFrameIsBlank) {
  this->expect_fault(fl::kFaultFrameBlank, [this] {
    for (int i = 0; i < fl::kImagePixels; ++i) this->frame_.pixels[i] = 0.5f + (i % 2) * 0.001f;
  });
}
TYPED_TEST(FlightExecutive, SaturatedFrame) {
  this->expect_fault(fl::kFaultFrameSaturated, [this] {
    for (int i = 0; i < fl::kImagePixels; ++i) this->frame_.pixels[i] = (i % 5 == 0) ? 0.3f : 1.0f;
  });
}
TYPED_TEST(FlightExecutive, NanPixel) {
  this->expect_fault(fl::kFaultFramePixel, [this] { this->frame_.pixels[17] = std::nanf(""); });
}
TYPED_TEST(FlightExecutive, PixelOutOfRange) {
  this->expect_fault(fl::kFaultFramePixel, [this] { this->frame_.pixels[3] = 1.5f; });
}
TYPED_TEST(FlightExecutive, NanSunDirection) {
  this->expect_fault(fl::kFaultFrameSun, [this] { this->frame_.sun_dir[1] = std::nanf(""); });
}
TYPED_TEST(FlightExecutive, SunDirectionOutOfRange) {
  this->expect_fault(fl::kFaultFrameSun, [this] { this->frame_.sun_dir[2] = 1.01f; });
}
TYPED_TEST(FlightExecutive, InfiniteSunDirection) {
  this->expect_fault(fl::kFaultFrameSun, [this] { this->frame_.sun_dir[0] = -INFINITY; });
}

// The network's context is the command the executive output the step before (any kind:
// a fallback too) over Tmax, the frame's sun and the acceleration residual of every
// step's altimeter (a faulted one too): the executive's outputs are those of policy_step
// given that context, bit for bit; and the context changes them (the committed random
// blob has live context weights).
TYPED_TEST(FlightExecutive, ContextIsThePreviousOutputAndTheFramesSun) {
  using A = TypeParam;
  this->cfg_.hold_steps = 0;  // a fault falls back at once: a non-network output
  ASSERT_EQ(fl::init(*this->g_, this->cfg_, *this->blob_), fl::InitStatus::kOk);
  fl::reset(*this->g_);
  auto state = std::make_unique<fl::PolicyState<A>>();
  auto scratch = std::make_unique<fl::PolicyScratch<A>>();
  fl::policy_reset(*state);
  fl::policy_clear_scratch(*scratch);
  float prev[3] = {0.0f, 0.0f, 0.0f};
  const fl::AccelModel model = fl::accel_model(this->cfg_);
  fl::AccelContext accel{};
  fl::accel_context_reset(accel, model);
  bool context_mattered = false;
  for (int k = 0; k < 8; ++k) {
    this->clean(k);
    if (k == 4) this->alt_.valid = false;  // one fallback step
    this->frame_.sun_dir[0] = 0.1f * static_cast<float>(k - 4);
    this->alt_.vertical_velocity_mps = -20.0f + 0.3f * static_cast<float>(k * k);
    const float residual =
        fl::accel_context_step(accel, model, prev, this->alt_.valid, this->alt_.vertical_velocity_mps);
    const fl::StepOutput o = this->again();
    if (k == 4) {
      ASSERT_NE(o.status & fl::kStatusFallback, 0u);
    } else {
      ASSERT_NE(o.status & fl::kStatusInferred, 0u) << k;
      const fl::PolicyContext ctx = fl::policy_context(prev, this->cfg_.tmax_n, this->frame_.sun_dir, residual);
      if (k >= 2) {
        EXPECT_NE(residual, 0.0f) << k;
      }
      float a[3], a0[3];
      auto other = std::make_unique<fl::PolicyState<A>>(*state);
      fl::policy_step<A>(*this->blob_, this->frame_.pixels, this->alt_.altitude_m, this->alt_.vertical_velocity_mps,
                         ctx, *state, *scratch, a);
      fl::policy_step<A>(*this->blob_, this->frame_.pixels, this->alt_.altitude_m, this->alt_.vertical_velocity_mps,
                         fl::PolicyContext{}, *other, *scratch, a0);
      const fl::ThrustCommand ref = fl::action_to_thrust(a, this->cfg_.tmax_n);
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(o.thrust_n[i], ref.thrust_n[i]) << "step " << k << " axis " << i;
        context_mattered = context_mattered || a[i] != a0[i];
      }
    }
    for (int i = 0; i < 3; ++i) prev[i] = o.thrust_n[i];
  }
  EXPECT_TRUE(context_mattered);
}

// A call with a time fault neither moves the acceleration residual nor burns the model's
// mass, and the next step is not differenced across it (its spacing is not the period).
TYPED_TEST(FlightExecutive, TimeFaultHoldsTheAccelerationResidual) {
  (void)this->run(0);
  this->clean(1);
  this->alt_.vertical_velocity_mps = -18.0f;  // 10 m/s^2 more than the model's
  (void)this->again();
  const fl::AccelContext before = this->g_->exec.accel;
  ASSERT_NE(before.residual, 0.0f);
  ASSERT_TRUE(before.has_prev);
  this->alt_.vertical_velocity_mps = -30.0f;  // repeated time stamp, another sample
  const fl::StepOutput o = this->again();
  ASSERT_NE(o.status & fl::kFaultTimeRepeated, 0u);
  EXPECT_EQ(this->g_->exec.accel.residual, before.residual);
  EXPECT_EQ(this->g_->exec.accel.mass_kg, before.mass_kg);
  EXPECT_FALSE(this->g_->exec.accel.has_prev);
  this->clean(2);
  (void)this->again();
  EXPECT_EQ(this->g_->exec.accel.residual, before.residual);  // nothing to difference
  EXPECT_TRUE(this->g_->exec.accel.has_prev);
}

TYPED_TEST(FlightExecutive, RepeatedCallTimeStamp) {
  this->expect_fault(fl::kFaultTimeRepeated, [this] {
    this->t_ = 0;
    this->frame_.t_us = -15000 + 1;
  });
}
TYPED_TEST(FlightExecutive, CallTimeGoesBackwards) {
  this->expect_fault(fl::kFaultTimeBackwards, [this] {
    this->t_ = -5;
    this->frame_.t_us = -10;
  });
}
TYPED_TEST(FlightExecutive, CallEarlyIsOffRate) {
  this->expect_fault(fl::kFaultOffRate, [this] {
    this->t_ -= 50000;
    this->frame_.t_us -= 50000;
  });
}
TYPED_TEST(FlightExecutive, CallLateIsOffRate) {
  this->expect_fault(fl::kFaultOffRate, [this] {
    this->t_ += 20000;
    this->frame_.t_us += 20000;
  });
}
TYPED_TEST(FlightExecutive, CallWithinToleranceIsOnRate) {
  this->run(0);
  this->clean(1);
  this->t_ += this->cfg_.period_tolerance_us;
  this->frame_.t_us += this->cfg_.period_tolerance_us;
  const fl::StepOutput o = this->again();
  EXPECT_EQ(this->faults(o), 0u);
}

TYPED_TEST(FlightExecutive, HoldsForHoldStepsThenFallsBackThenRecovers) {
  const fl::StepOutput valid = this->run(0);
  const std::uint32_t k = this->cfg_.hold_steps;
  for (std::uint32_t i = 1; i <= k + 3; ++i) {
    this->clean(static_cast<int>(i));
    const fl::StepOutput o = fl::step(*this->g_, nullptr, this->alt_, this->t_);
    if (i <= k) {
      this->expect_hold(o, valid);
    } else {
      this->expect_fallback(o);
    }
  }
  EXPECT_EQ(this->g_->telemetry.holds, k);
  EXPECT_EQ(this->g_->telemetry.fallbacks, 3u);
  EXPECT_EQ(this->g_->telemetry.consecutive_faulted, k + 3);
  const fl::StepOutput o = this->run(static_cast<int>(k) + 4);
  EXPECT_EQ(this->faults(o), 0u);
  EXPECT_NE(o.status & fl::kStatusInferred, 0u);
  EXPECT_EQ(this->g_->telemetry.consecutive_faulted, 0u);
}

TYPED_TEST(FlightExecutive, FaultBeforeAnyValidCommandFallsBack) {
  this->clean(0);
  this->alt_.valid = false;
  this->expect_fallback(this->again());
}

TYPED_TEST(FlightExecutive, ResetZeroesTheHiddenStateAndRepeatsTheEpisode) {
  fl::StepOutput first[10];
  for (int k = 0; k < 10; ++k) first[k] = this->run(k);
  bool nonzero = false;
  for (int i = 0; i < fl::kGruHidden; ++i) nonzero = nonzero || this->g_->policy.h[i] != 0;
  EXPECT_TRUE(nonzero);
  fl::reset(*this->g_);
  for (int i = 0; i < fl::kGruHidden; ++i) ASSERT_EQ(this->g_->policy.h[i], 0) << i;
  EXPECT_EQ(this->g_->telemetry.steps, 0u);
  for (int k = 0; k < 10; ++k) {
    const fl::StepOutput o = this->run(k);
    ASSERT_EQ(std::memcmp(&o, &first[k], sizeof o), 0) << "step " << k;
  }
}

TYPED_TEST(FlightExecutive, SaturationIsReportedAndCounted) {
  // A large fc3 bias drives every axis past the clamp (float set modified, re-quantised).
  auto f = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  for (int i = 0; i < 3; ++i) f->fc3.bias[i] = i == 1 ? -10.0f : 10.0f;
  fl::finalise_blob(*f);
  if constexpr (std::is_same_v<TypeParam, fl::ArithQ15>) {
    fl::quantise_blob(*f, *this->blob_);
  } else {
    *this->blob_ = *f;
  }
  ASSERT_EQ(fl::init(*this->g_, this->cfg_, *this->blob_), fl::InitStatus::kOk);
  const fl::StepOutput o = this->run(0);
  EXPECT_NE(o.status & fl::kStatusSaturated, 0u);
  EXPECT_EQ(this->g_->telemetry.saturations, 1u);
  const double n = std::sqrt(double{o.thrust_n[0]} * o.thrust_n[0] + double{o.thrust_n[1]} * o.thrust_n[1] +
                             double{o.thrust_n[2]} * o.thrust_n[2]);
  EXPECT_LE(n, this->cfg_.tmax_n);
  EXPECT_GT(n, 0.999 * this->cfg_.tmax_n);
}

TYPED_TEST(FlightExecutive, NotInitialisedGivesZeroThrustAndAFault) {
  auto g = std::make_unique<fl::FlightGuidance<TypeParam>>();  // value-initialised: not init()ed
  this->clean(0);
  const fl::StepOutput o = fl::step(*g, &this->frame_, this->alt_, this->t_);
  EXPECT_NE(o.status & fl::kFaultNotInitialised, 0u);
  EXPECT_EQ(o.thrust_n[2], 0.0f);
  auto bad = std::make_unique<typename TypeParam::Blob>(committed<TypeParam>());
  bad->format_version = 99;
  ASSERT_NE(fl::init(*g, this->cfg_, *bad), fl::InitStatus::kOk);
  EXPECT_NE(fl::step(*g, &this->frame_, this->alt_, this->t_).status & fl::kFaultNotInitialised, 0u);
}

// Steps of one full scrub pass at the configured slice.
template <class A>
int scrub_pass_steps(const fl::FlightConfig& c) {
  const auto size = static_cast<int>(sizeof(typename A::Blob));
  const auto slice = static_cast<int>(c.scrub_bytes_per_step);
  return (size + slice - 1) / slice;
}

// The state read-out (telemetry): on every inferred step with a fitted read-out, the
// estimate of the state the step left, flagged; on a held step, no flag and zeros; a blob
// without one (estimate = 0) never flags; a flag other than 0 or 1 is refused.
TYPED_TEST(FlightExecutive, TheStateEstimateIsReportedOnlyWhenTheNetworkRan) {
  ASSERT_EQ(this->blob_->estimate, 1u);
  auto scratch = std::make_unique<fl::PolicyScratch<TypeParam>>();
  for (int k = 0; k < 3; ++k) {
    const fl::StepOutput o = this->run(k);
    ASSERT_NE(o.status & fl::kStatusEstimate, 0u) << k;
    const fl::StateEstimate e = fl::policy_estimate<TypeParam>(*this->blob_, this->g_->policy, *scratch);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(o.estimate.r_m[i], e.r_m[i]) << k;
      EXPECT_EQ(o.estimate.v_mps[i], e.v_mps[i]) << k;
    }
  }
  this->clean(3);
  const fl::StepOutput held = fl::step(*this->g_, nullptr, this->alt_, this->t_);  // no frame: a hold
  EXPECT_EQ(held.status & fl::kStatusEstimate, 0u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(held.estimate.r_m[i], 0.0f);

  auto none = std::make_unique<typename TypeParam::Blob>(*this->blob_);
  none->estimate = 0u;
  none->content_hash = fl::blob_hash(*none);
  auto g = std::make_unique<fl::FlightGuidance<TypeParam>>();
  ASSERT_EQ(fl::init(*g, this->cfg_, *none), fl::InitStatus::kOk);
  fl::reset(*g);
  this->clean(0);
  const fl::StepOutput o = fl::step(*g, &this->frame_, this->alt_, this->t_);
  EXPECT_NE(o.status & fl::kStatusInferred, 0u);
  EXPECT_EQ(o.status & fl::kStatusEstimate, 0u);
  none->estimate = 2u;
  none->content_hash = fl::blob_hash(*none);
  EXPECT_EQ(fl::init(*g, this->cfg_, *none), fl::InitStatus::kBlobEstimate);
}

TYPED_TEST(FlightExecutive, AnUntouchedBlobPassesEveryScrubPass) {
  const int pass = scrub_pass_steps<TypeParam>(this->cfg_);
  for (int k = 0; k < 3 * pass + 1; ++k) {
    const fl::StepOutput o = this->run(k);
    ASSERT_EQ(o.status & fl::kStatusInferred, fl::kStatusInferred) << k;
  }
  EXPECT_EQ(this->g_->scrub.passes, 3u);
  EXPECT_FALSE(this->g_->scrub.failed);
  EXPECT_EQ(this->g_->telemetry.fault_counts[15], 0u);
}

// A single-event upset: one bit of the weight memory flipped after init(), at positions
// spread over the blob (head, a GRU weight, the last tensor, the content hash itself).
TYPED_TEST(FlightExecutive, AFlippedWeightBitIsCaughtWithinTwoPassesAndLatches) {
  const int pass = scrub_pass_steps<TypeParam>(this->cfg_);
  const std::size_t size = sizeof(typename TypeParam::Blob);
  for (const std::size_t byte : {std::size_t{9}, size / 3, size - 20, size - 1}) {
    for (const int bit : {0, 7}) {
      ASSERT_EQ(fl::init(*this->g_, this->cfg_, *this->blob_), fl::InitStatus::kOk);
      fl::reset(*this->g_);
      for (int k = 0; k < 5; ++k) ASSERT_EQ(this->run(k).status & fl::kFaultMask, 0u);
      auto* bytes = reinterpret_cast<unsigned char*>(this->blob_.get());
      bytes[byte] ^= static_cast<unsigned char>(1u << bit);
      int caught = -1;
      for (int k = 5; k <= 5 + 2 * pass && caught < 0; ++k) {
        if ((this->run(k).status & fl::kFaultWeights) != 0u) caught = k;
      }
      bytes[byte] ^= static_cast<unsigned char>(1u << bit);  // repaired: the latch stays
      ASSERT_GE(caught, 0) << "byte " << byte << " bit " << bit;
      // Within two passes of the flip: the pass in progress may have read the byte before.
      EXPECT_LE(caught - 5, 2 * pass) << "byte " << byte;
      const fl::StepOutput held = this->run(caught + 1);
      EXPECT_NE(held.status & fl::kFaultWeights, 0u);
      EXPECT_EQ(held.status & fl::kStatusInferred, 0u);
      fl::reset(*this->g_);  // a new episode does not clear it either
      EXPECT_NE(this->run(caught + 2).status & fl::kFaultWeights, 0u);
      this->expect_fallback(this->run(caught + 3));
    }
  }
  // A fresh init() on the repaired blob clears the latch.
  ASSERT_EQ(fl::init(*this->g_, this->cfg_, *this->blob_), fl::InitStatus::kOk);
  fl::reset(*this->g_);
  EXPECT_EQ(this->run(0).status & fl::kStatusInferred, fl::kStatusInferred);
}

TYPED_TEST(FlightExecutive, WithTheScrubOffAFlipIsNotSeenAndOutputsAreUnchanged) {
  // The scrub reads the weights and never writes: the outputs are the same with it on.
  fl::FlightConfig off = this->cfg_;
  off.scrub_bytes_per_step = 0u;
  auto g2 = std::make_unique<fl::FlightGuidance<TypeParam>>();
  ASSERT_EQ(fl::init(*g2, off, *this->blob_), fl::InitStatus::kOk);
  fl::reset(*g2);
  for (int k = 0; k < 60; ++k) {
    const fl::StepOutput a = this->run(k);
    const fl::StepOutput b = fl::step(*g2, &this->frame_, this->alt_, this->t_);
    ASSERT_EQ(a.status, b.status) << k;
    for (int i = 0; i < 3; ++i) ASSERT_EQ(a.thrust_n[i], b.thrust_n[i]) << k;
  }
  reinterpret_cast<unsigned char*>(this->blob_.get())[sizeof(typename TypeParam::Blob) - 1] ^= 1u;
  for (int k = 60; k < 200; ++k) {
    this->clean(k);
    EXPECT_EQ(fl::step(*g2, &this->frame_, this->alt_, this->t_).status & fl::kFaultWeights, 0u) << k;
  }
}

TEST(FlightCrc32, CheckValueAndChaining) {
  const char* s = "123456789";
  const auto* b = reinterpret_cast<const std::uint8_t*>(s);
  EXPECT_EQ(fl::crc32(b, 9), 0xCBF43926u);  // the IEEE CRC-32 check value
  EXPECT_EQ(fl::crc32(b + 4, 5, fl::crc32(b, 4)), 0xCBF43926u);
  EXPECT_EQ(fl::crc32(b, 0), 0u);
}

TEST(FlightExecutiveF32, NonFiniteActionIsANumericFaultAndResetsTheState) {
  auto blob = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  auto g = std::make_unique<fl::GuidanceF32>();
  ASSERT_EQ(fl::init(*g, fl::FlightConfig{}, *blob), fl::InitStatus::kOk);
  fl::FlightCameraFrame frame{};
  Rng rng(4);
  flight_test::random_image(rng, frame.pixels);
  frame.t_us = -1000;
  const fl::FlightAltimeterSample alt{1500.0f, -10.0f, true};
  const fl::StepOutput valid = fl::step(*g, &frame, alt, 0);
  ASSERT_NE(valid.status & fl::kStatusInferred, 0u);
  blob->fc3.bias[1] = std::nanf("");  // corrupt the (already validated) weights in RAM
  frame.t_us = kPeriod - 1000;
  const fl::StepOutput o = fl::step(*g, &frame, alt, kPeriod);
  EXPECT_NE(o.status & fl::kFaultNumeric, 0u);
  EXPECT_NE(o.status & fl::kStatusHold, 0u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(o.thrust_n[i], valid.thrust_n[i]);
  for (int i = 0; i < fl::kGruHidden; ++i) ASSERT_EQ(g->policy.h[i], 0.0f) << i;
}

TEST(FlightExecutiveChecks, AltimeterAndPixelChecksArePure) {
  const fl::FlightConfig c;
  EXPECT_EQ(fl::check_altimeter(c, {100.0f, -5.0f, true}), 0u);
  EXPECT_EQ(fl::check_altimeter(c, {c.altitude_min_m - 1.0f, -5.0f, true}), fl::kFaultAltRange);
  EXPECT_EQ(fl::check_altimeter(c, {100.0f, c.vz_min_mps - 1.0f, true}), fl::kFaultAltRange);
  float px[fl::kImagePixels];
  for (int i = 0; i < fl::kImagePixels; ++i) px[i] = static_cast<float>(i % 7) / 7.0f;
  EXPECT_EQ(fl::check_frame_pixels(c, px), 0u);
  px[0] = -0.01f;
  EXPECT_EQ(fl::check_frame_pixels(c, px), fl::kFaultFramePixel);
  px[0] = INFINITY;
  EXPECT_EQ(fl::check_frame_pixels(c, px), fl::kFaultFramePixel);
}

// config_valid: the defaults pass; each value alone not finite, or each condition alone
// broken, is refused.
TEST(FlightConfigValid, EveryConditionIsChecked) {
  ASSERT_TRUE(fl::config_valid(fl::FlightConfig{}));
  float fl::FlightConfig::*const floats[] = {&fl::FlightConfig::tmax_n,
                                             &fl::FlightConfig::altitude_min_m,
                                             &fl::FlightConfig::altitude_max_m,
                                             &fl::FlightConfig::vz_min_mps,
                                             &fl::FlightConfig::vz_max_mps,
                                             &fl::FlightConfig::blank_min_contrast,
                                             &fl::FlightConfig::saturated_level,
                                             &fl::FlightConfig::saturated_max_fraction,
                                             &fl::FlightConfig::fallback_thrust_up_n};
  for (auto field : floats) {
    fl::FlightConfig c;
    c.*field = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(fl::config_valid(c));
    c.*field = std::numeric_limits<float>::infinity();
    EXPECT_FALSE(fl::config_valid(c));
  }
  void (*const broken[])(fl::FlightConfig&) = {
      [](fl::FlightConfig& c) { c.tmax_n = 0.0f; },
      [](fl::FlightConfig& c) { c.period_us += 1; },
      [](fl::FlightConfig& c) { c.period_tolerance_us = -1; },
      [](fl::FlightConfig& c) { c.period_tolerance_us = c.period_us; },
      [](fl::FlightConfig& c) { c.max_frame_age_us = -1; },
      [](fl::FlightConfig& c) { c.altitude_min_m = c.altitude_max_m; },
      [](fl::FlightConfig& c) { c.vz_min_mps = c.vz_max_mps; },
      [](fl::FlightConfig& c) { c.blank_min_contrast = -0.01f; },
      [](fl::FlightConfig& c) { c.saturated_level = 0.0f; },
      [](fl::FlightConfig& c) { c.saturated_level = 1.01f; },
      [](fl::FlightConfig& c) { c.saturated_max_fraction = -0.01f; },
      [](fl::FlightConfig& c) { c.saturated_max_fraction = 1.01f; },
      [](fl::FlightConfig& c) { c.hold_steps = 1001u; },
      [](fl::FlightConfig& c) { c.fallback_thrust_up_n = -1.0f; },
      [](fl::FlightConfig& c) { c.fallback_thrust_up_n = c.tmax_n + 1.0f; },
      [](fl::FlightConfig& c) { c.scrub_bytes_per_step = fl::kMaxScrubBytesPerStep + 1u; }};
  int k = 0;
  for (auto change : broken) {
    fl::FlightConfig c;
    change(c);
    EXPECT_FALSE(fl::config_valid(c)) << "condition " << k++;
  }
  fl::FlightConfig edge;  // the inclusive ends are accepted
  edge.period_tolerance_us = 0;
  edge.max_frame_age_us = 0;
  edge.blank_min_contrast = 0.0f;
  edge.saturated_level = 1.0f;
  edge.saturated_max_fraction = 1.0f;
  edge.hold_steps = 1000u;
  edge.fallback_thrust_up_n = edge.tmax_n;
  edge.scrub_bytes_per_step = fl::kMaxScrubBytesPerStep;
  EXPECT_TRUE(fl::config_valid(edge));
  edge.scrub_bytes_per_step = 0u;  // the scrub off
  EXPECT_TRUE(fl::config_valid(edge));
}

}  // namespace

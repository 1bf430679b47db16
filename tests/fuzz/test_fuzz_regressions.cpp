// tests/fuzz/test_fuzz_regressions.cpp - regression tests of the findings of the fuzz
// targets (tests/fuzz/), each beside the crashing input kept in the target's corpus.
// Built with -fsanitize=signed-integer-overflow (fatal), so the undefined behaviour
// itself fails the test, not only a wrong result.
#include <gtest/gtest.h>

#include <climits>
#include <memory>

#include "generated/shipped_weights.hpp"
#include "pinpoint/flight/weights.hpp"

namespace fl = pinpoint::flight;

// fuzz_weight_blob, corpus/weight_blob/q15_exponent_overflow: a fixed-point blob whose
// weight exponent is INT_MAX made validate_blob compute weight_frac + input_frac in int
// (signed overflow, UBSan report) before the range check rejected it.
TEST(fuzz_regressions, weight_frac_near_int_max_is_rejected_without_overflow) {
  for (const int wf : {INT_MAX, INT_MAX - 5, INT_MIN, INT_MIN + 5}) {
    auto blob = std::make_unique<fl::WeightBlobQ15>(fl::shipped::kWeightsQ15);
    blob->gru_hh.q.weight_frac = wf;
    blob->content_hash = fl::blob_hash(*blob);
    EXPECT_EQ(fl::validate_blob(*blob), fl::InitStatus::kBlobExponent) << "weight_frac " << wf;
  }
  EXPECT_EQ(fl::validate_blob(fl::shipped::kWeightsQ15), fl::InitStatus::kOk);
}

// docs/icd.md states the module to the bit: its accuracy figures (§8) are measurements,
// measured again here, and its blob layout (§6) is what the compiler lays out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>

#include "flight_accuracy.hpp"
#include "generated/random_seed1.hpp"
#include "generated/shipped_weights.hpp"
#include "pinpoint/flight/link.hpp"
#include "pinpoint/flight/status.hpp"
#include "pinpoint/flight/weights.hpp"

namespace {

namespace fl = pinpoint::flight;

std::string icd() {
  std::ifstream in(std::string(PINPOINT_SOURCE_DIR) + "/docs/icd.md");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The value cell of the table row "| label | value | ... |" (NaN when absent).
double stated(const std::string& label) {
  const std::string doc = icd();
  const std::string key = "\n| " + label + " | ";
  const std::size_t at = doc.find(key);
  if (at == std::string::npos) return std::nan("");
  const std::size_t begin = at + key.size();
  return std::stod(doc.substr(begin, doc.find(" |", begin) - begin));
}

// Three significant digits: the stated value is the measured one rounded.
void expect_stated(const std::string& label, double measured) {
  const double s = stated(label);
  ASSERT_FALSE(std::isnan(s)) << "docs/icd.md has no row '" << label << "'";
  const double digit = std::pow(10.0, std::floor(std::log10(measured)) - 2.0);
  EXPECT_LE(std::fabs(s - measured), 0.5 * digit + 1e-12 * measured)
      << label << ": docs/icd.md states " << s << ", measured " << measured;
}

}  // namespace

TEST(FlightIcd, ActivationAccuraciesAreTheStatedOnes) {
  const double tanh_err = flight_test::tanh_f32_max_error();
  const double sigmoid_err = flight_test::sigmoid_f32_max_error();
  expect_stated("tanh_f32 vs std::tanh", tanh_err);
  expect_stated("sigmoid_f32 vs 1/(1+exp(-x))", sigmoid_err);
  EXPECT_LT(tanh_err, 5.0e-7);  // the trainer's float noise floor
  EXPECT_LT(sigmoid_err, 5.0e-7);
  const flight_test::Q15ActivationErrors q = flight_test::q15_activation_errors();
  EXPECT_EQ(stated("tanh_q15 vs tanh_f32 [LSB]"), q.tanh_lsb);
  EXPECT_EQ(stated("sigmoid_q15 vs sigmoid_f32 [LSB]"), q.sigmoid_lsb);
}

TEST(FlightIcd, PolicyAccuraciesAreTheStatedOnes) {
  expect_stated("float policy vs double reference", flight_test::float_policy_errors().action);
  namespace gen = fl::generated::random_seed1;
  expect_stated("fixed vs float, random_seed1.hpp [%]",
                100.0 * flight_test::fixed_policy_errors(gen::kWeightsF32, gen::kWeightsQ15, 500).max);
  expect_stated("fixed vs float, shipped weights [%]",
                100.0 * flight_test::fixed_policy_errors(fl::shipped::kWeightsF32, fl::shipped::kWeightsQ15, 502).max);
}

// §6: field widths, offsets and the only padding (in the fixed blob).
TEST(FlightIcd, BlobLayoutIsTheStatedOne) {
  EXPECT_EQ(sizeof(fl::ShapeSignature), 48u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, norm), 56u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, estimate), 92u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, conv1), 96u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, gru_hh), 132140u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, est1), 209968u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, est2), 219448u);
  EXPECT_EQ(offsetof(fl::WeightBlobF32, content_hash), 220248u);
  EXPECT_EQ(sizeof(fl::WeightBlobF32), 220256u);
  EXPECT_EQ(offsetof(fl::WeightBlobQ15, gru_hh), 66660u);
  EXPECT_EQ(offsetof(fl::WeightBlobQ15, gru_hh) + offsetof(decltype(fl::WeightBlobQ15::gru_hh), bias), 98636u);
  EXPECT_EQ(offsetof(fl::WeightBlobQ15, fc3), 105956u);
  EXPECT_EQ(offsetof(fl::WeightBlobQ15, est2), 110964u);
  EXPECT_EQ(offsetof(fl::WeightBlobQ15, content_hash), 111384u);
  EXPECT_EQ(sizeof(fl::WeightBlobQ15), 111392u);
}

TEST(FlightIcd, InitStatusTextsAreConstexpr) {
  static_assert(fl::to_string(fl::InitStatus::kOk)[0] == 'a', "constexpr to_string");
  EXPECT_STREQ(fl::to_string(fl::InitStatus::kBlobHash), "content hash mismatch (corrupted or edited)");
  EXPECT_STREQ(fl::to_string(fl::InitStatus::kConfig), "invalid flight configuration");
  EXPECT_STREQ(fl::to_string(fl::InitStatus::kBlobEstimate), "state read-out flag neither 0 nor 1");
}

// The link's payload lengths as the ICD's "**X payload** (..., L = N" lines state them.
TEST(FlightIcd, LinkPayloadLengthsAreTheStatedOnes) {
  const std::string doc = icd();
  auto stated_length = [&doc](const std::string& what) -> long {
    const std::size_t at = doc.find("**" + what + " payload** (");
    if (at == std::string::npos) return -1;
    const std::size_t l = doc.find("L = ", at);
    return l == std::string::npos ? -1 : std::stol(doc.substr(l + 4));
  };
  EXPECT_EQ(stated_length("Command"), static_cast<long>(pinpoint::flight::link::kCommandPayloadBytes));
  EXPECT_EQ(stated_length("Sensor"), static_cast<long>(pinpoint::flight::link::kSensorPayloadBytes));
}

// The GRU cell: float against the double PyTorch-equation reference, fixed point bit for
// bit against the integer reference, over multi-step sequences (the state carries).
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

TEST(FlightGru, FloatMatchesDoubleReferenceOverASequence) {
  auto w = flight_test::random_blob(9, 1.5);
  Rng rng(10);
  float h[fl::kGruHidden] = {};
  std::vector<double> hd(fl::kGruHidden, 0.0);
  float scratch[fl::gru_scratch_size<fl::Gru>()];
  double max_err = 0.0;
  for (int step = 0; step < 100; ++step) {
    float x[fl::kGruInputs];
    std::vector<double> xd(fl::kGruInputs);
    for (int i = 0; i < fl::kGruInputs; ++i) {
      x[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
      xd[static_cast<std::size_t>(i)] = x[i];
    }
    fl::gru_step<fl::Gru, fl::ArithF32>(w->gru_ih, w->gru_hh, x, h, scratch);
    flight_test::ref::gru(w->gru_ih, w->gru_hh, xd, hd);
    for (int i = 0; i < fl::kGruHidden; ++i) {
      const double e = std::fabs(h[i] - hd[static_cast<std::size_t>(i)]);
      max_err = std::fmax(max_err, e);
      // h is in (-1, 1): 1e-5 absolute = 1e-5 relative to full scale.
      ASSERT_LT(e, 1.0e-5) << "step " << step << " unit " << i;
    }
  }
  std::printf("GRU float vs double: max |dh| = %.3g over 100 steps\n", max_err);
}

TEST(FlightGru, ResetGateActsOnTheHiddenProductOnly) {
  // PyTorch's n = tanh(W_in x + b_in + r * (W_hn h + b_hn)): with W_ih = 0 and r -> 0
  // (b_ir very negative) the candidate ignores h and its biases: n = tanh(b_in).
  auto w = flight_test::random_blob(12);
  for (float& v : w->gru_ih.weight) v = 0.0f;
  for (int i = 0; i < fl::kGruHidden; ++i) {
    w->gru_ih.bias[i] = -50.0f;                     // r = 0
    w->gru_ih.bias[fl::kGruHidden + i] = -50.0f;    // z = 0: h' = n
    w->gru_ih.bias[2 * fl::kGruHidden + i] = 0.3f;  // b_in
  }
  float h[fl::kGruHidden];
  for (int i = 0; i < fl::kGruHidden; ++i) h[i] = 0.9f;
  float x[fl::kGruInputs] = {};
  float scratch[fl::gru_scratch_size<fl::Gru>()];
  fl::gru_step<fl::Gru, fl::ArithF32>(w->gru_ih, w->gru_hh, x, h, scratch);
  for (int i = 0; i < fl::kGruHidden; ++i) {
    EXPECT_NEAR(h[i], std::tanh(0.3), 1e-6) << i;
  }
}

TEST(FlightGru, FixedIsBitExactAgainstIntegerReference) {
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    auto f = flight_test::random_blob(seed, seed == 23u ? 4.0 : 1.0);
    auto q = flight_test::quantised(*f);
    Rng rng(seed + 100);
    std::int16_t h[fl::kGruHidden] = {};
    std::vector<std::int16_t> hr(fl::kGruHidden, 0);
    std::int32_t scratch[fl::gru_scratch_size<fl::Gru>()];
    for (int step = 0; step < 60; ++step) {
      std::int16_t x[fl::kGruInputs];
      for (std::int16_t& v : x) v = static_cast<std::int16_t>(rng.integer(-32768, 32767));
      std::vector<std::int16_t> xr(x, x + fl::kGruInputs);
      fl::gru_step<fl::Gru, fl::ArithQ15>(q->gru_ih, q->gru_hh, x, h, scratch);
      flight_test::refq::gru(q->gru_ih, q->gru_hh, xr, hr);
      const long bad = flight_test::first_mismatch(h, hr.data(), fl::kGruHidden);
      ASSERT_EQ(bad, -1) << "seed " << seed << " step " << step << ": first mismatching unit " << bad << " ("
                         << h[bad < 0 ? 0 : bad] << " vs " << hr[static_cast<std::size_t>(bad < 0 ? 0 : bad)] << ")";
    }
  }
}

TEST(FlightGru, FixedTracksFloatPerGateWithinBudget) {
  // One step from the same (quantised) inputs: the fixed h' within 2e-3 of the float h'.
  auto f = flight_test::random_blob(31);
  auto q = flight_test::quantised(*f);
  Rng rng(32);
  float hf[fl::kGruHidden];
  std::int16_t hq[fl::kGruHidden];
  float xf[fl::kGruInputs];
  std::int16_t xq[fl::kGruInputs];
  for (int i = 0; i < fl::kGruHidden; ++i) {
    hq[i] = static_cast<std::int16_t>(rng.integer(-30000, 30000));
    hf[i] = static_cast<float>(hq[i]) / 32768.0f;
  }
  for (int i = 0; i < fl::kGruInputs; ++i) {
    xq[i] = static_cast<std::int16_t>(rng.integer(-30000, 30000));
    xf[i] = static_cast<float>(xq[i]) / 32768.0f;
  }
  float sf[fl::gru_scratch_size<fl::Gru>()];
  std::int32_t sq[fl::gru_scratch_size<fl::Gru>()];
  fl::gru_step<fl::Gru, fl::ArithF32>(f->gru_ih, f->gru_hh, xf, hf, sf);
  fl::gru_step<fl::Gru, fl::ArithQ15>(q->gru_ih, q->gru_hh, xq, hq, sq);
  double max_gate = 0.0;
  for (int j = 0; j < fl::Gru::kGates * 2; ++j) {
    max_gate = std::fmax(max_gate, std::fabs(sf[j] - sq[j] / 65536.0));
  }
  double max_h = 0.0;
  for (int i = 0; i < fl::kGruHidden; ++i) {
    max_h = std::fmax(max_h, std::fabs(hf[i] - hq[i] / 32768.0));
  }
  std::printf("GRU fixed vs float, one step: max gate pre-activation error %.3g, max |dh| %.3g\n", max_gate, max_h);
  EXPECT_LT(max_gate, 2.0e-3);
  EXPECT_LT(max_h, 2.0e-3);
}

}  // namespace

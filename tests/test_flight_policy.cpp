// The whole policy: float against the double reference, fixed point bit for bit against
// the integer reference, fixed against float over 10 000 random steps (the budget), and
// the action -> thrust mapping.
#include <gtest/gtest.h>

#include <string>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "flight_accuracy.hpp"
#include "flight_reference.hpp"
#include "pinpoint/flight/policy.hpp"
#include "pinpoint/flight/thrust.hpp"
#include "generated/random_seed1.hpp"
#include "generated/shipped_weights.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace fx = pinpoint::flight::fx;
namespace gen = pinpoint::flight::generated::random_seed1;
using flight_test::Rng;

using flight_test::Net;
using flight_test::Obs;
using flight_test::random_obs;

// Float policy vs double: |a - a_ref| <= 1e-5 * max(|a_ref|, 1) per action component
// (1e-5 of the full scale +-1 of the action; relative above it).
TEST(FlightPolicy, FloatMatchesDoubleReference) {
  const flight_test::FloatPolicyErrors e = flight_test::float_policy_errors();
  std::printf("policy float32 vs double: max action error %.3g (of full scale), hidden state %.3g\n", e.action,
              e.hidden);
  EXPECT_LE(e.action, 1.0e-5);
  EXPECT_LE(e.hidden, 1.0e-5);
}

TEST(FlightPolicy, FixedIsBitExactAgainstIntegerReference) {
  auto f = flight_test::random_blob(77, 2.0);
  auto q = flight_test::quantised(*f);
  auto net = std::make_unique<Net<fl::ArithQ15>>();
  std::vector<std::int16_t> h(fl::kGruHidden, 0);
  Rng rng(78);
  Obs o;
  for (int step = 0; step < 100; ++step) {
    random_obs(rng, o);
    float a[3];
    fl::policy_step<fl::ArithQ15>(*q, o.pixels, o.alt, o.vz, o.ctx, net->state, net->scratch, a);
    const std::array<std::int32_t, 3> r = flight_test::refq::policy(*q, o.pixels, o.alt, o.vz, o.ctx, h);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(a[i], fl::ArithQ15::pre_to_float(r[static_cast<std::size_t>(i)])) << "step " << step << " action " << i;
      ASSERT_EQ(net->scratch.out[i], r[static_cast<std::size_t>(i)]) << "step " << step;
    }
    const long bad = flight_test::first_mismatch(net->state.h, h.data(), fl::kGruHidden);
    ASSERT_EQ(bad, -1) << "step " << step << ": first mismatching hidden unit " << bad;
  }
}

// The state read-out (weight format 5) after every step of a random episode: float
// against the double reference on the reference's own hidden state (1e-5 of the
// output's full scale), fixed bit for bit against the integer reference, and fixed
// against float (printed, and within 1 % of the full scale: 10 m, 0.5 m/s).
TEST(FlightEstimate, FloatMatchesDoubleFixedMatchesIntegerAndBothAgree) {
  auto f = flight_test::random_blob(77, 2.0);
  auto q = flight_test::quantised(*f);
  ASSERT_EQ(f->estimate, 1u);
  auto nf = std::make_unique<Net<fl::ArithF32>>();
  auto nq = std::make_unique<Net<fl::ArithQ15>>();
  std::vector<double> h(fl::kGruHidden, 0.0);
  std::vector<std::int16_t> hq(fl::kGruHidden, 0);
  Rng rng(79);
  Obs o;
  double worst_ref = 0.0, worst_fixed = 0.0;
  for (int step = 0; step < 200; ++step) {
    random_obs(rng, o);
    float a[3];
    fl::policy_step<fl::ArithF32>(*f, o.pixels, o.alt, o.vz, o.ctx, nf->state, nf->scratch, a);
    fl::policy_step<fl::ArithQ15>(*q, o.pixels, o.alt, o.vz, o.ctx, nq->state, nq->scratch, a);
    (void)flight_test::ref::policy(*f, o.pixels, o.alt, o.vz, o.ctx, h);
    (void)flight_test::refq::policy(*q, o.pixels, o.alt, o.vz, o.ctx, hq);
    // The float read-out of the reference's own state isolates the read-out's error.
    auto nr = std::make_unique<Net<fl::ArithF32>>();
    for (int i = 0; i < fl::kGruHidden; ++i) nr->state.h[i] = static_cast<float>(h[static_cast<std::size_t>(i)]);
    const fl::StateEstimate er = fl::policy_estimate<fl::ArithF32>(*f, nr->state, nr->scratch);
    const fl::StateEstimate ef = fl::policy_estimate<fl::ArithF32>(*f, nf->state, nf->scratch);
    const fl::StateEstimate eq = fl::policy_estimate<fl::ArithQ15>(*q, nq->state, nq->scratch);
    const std::array<double, 6> ref = flight_test::ref::estimate(*f, h);
    const std::vector<std::int32_t> refq = flight_test::refq::estimate(*q, hq);
    for (int i = 0; i < 6; ++i) {
      const double scale = i < 3 ? fl::kEstimatePosScaleM : fl::kEstimateVelScaleMps;
      const float got_r = i < 3 ? er.r_m[i] : er.v_mps[i - 3];
      const float got_f = i < 3 ? ef.r_m[i] : ef.v_mps[i - 3];
      const float got_q = i < 3 ? eq.r_m[i] : eq.v_mps[i - 3];
      worst_ref = std::max(worst_ref, std::fabs(got_r - ref[static_cast<std::size_t>(i)]) / scale);
      worst_fixed = std::max(worst_fixed, std::fabs(double{got_q} - got_f) / scale);
      ASSERT_EQ(got_q, fl::ArithQ15::pre_to_float(refq[static_cast<std::size_t>(i)]) * static_cast<float>(scale))
          << "step " << step << " output " << i;
    }
  }
  std::printf("state read-out: float vs double %.3g, fixed vs float %.4f %% of full scale\n", worst_ref,
              100.0 * worst_fixed);
  EXPECT_LE(worst_ref, 1.0e-5);
  EXPECT_LE(worst_fixed, 0.01);
}

// A bit flipped in the fixed blob after init() (before the scrub sees it) may put an
// exponent outside the window init() checked: the kernels must give numbers, not an
// undefined shift or an int64 overflow (the sanitizer build runs this).
TEST(FlightPolicy, ExponentsOutsideTheirWindowGiveNumbersNotUndefinedBehaviour) {
  auto q = flight_test::quantised(*flight_test::random_blob(81));
  auto net = std::make_unique<Net<fl::ArithQ15>>();
  Rng rng(82);
  Obs o;
  const int bad[] = {-1, 31, 1 << 30, -(1 << 30), 2147483647, -2147483647 - 1};
  for (int v : bad) {
    q->fc1.q.bias_frac = v;
    q->gru_hh.q.weight_frac = v;
    q->est1.q.bias_frac = v;
    random_obs(rng, o);
    float a[3];
    fl::policy_step<fl::ArithQ15>(*q, o.pixels, o.alt, o.vz, o.ctx, net->state, net->scratch, a);
    const fl::StateEstimate e = fl::policy_estimate<fl::ArithQ15>(*q, net->state, net->scratch);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(std::isfinite(a[i])) << v;
      EXPECT_TRUE(std::isfinite(e.r_m[i])) << v;
    }
  }
}

double clamp1(double v) { return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v); }

// The fixed-point budget: max |a_fixed - a_float| <= 1 % of full scale (the clamp range
// +-1 of the action) over 10 000 random steps (20 episodes of 500 steps, state carried),
// on the committed random-weight header, on a second random set and on the shipped
// (trained) weights.
TEST(FlightPolicy, FixedWithinOnePercentOfFloatOver10000Steps) {
  auto other = flight_test::random_blob(2024);
  auto other_q = flight_test::quantised(*other);
  const fl::WeightBlobF32* fw[3] = {&gen::kWeightsF32, other.get(), &fl::shipped::kWeightsF32};
  const fl::WeightBlobQ15* qw[3] = {&gen::kWeightsQ15, other_q.get(), &fl::shipped::kWeightsQ15};
  const std::string names[3] = {"random_seed1.hpp", "random 2024", std::string("shipped ") + fl::shipped::kName};
  for (int set = 0; set < 3; ++set) {
    const flight_test::FixedPolicyErrors e =
        flight_test::fixed_policy_errors(*fw[set], *qw[set], 500 + static_cast<std::uint64_t>(set));
    std::printf(
        "weights %s: fixed vs float over 10000 steps: max action error %.4f %% of full "
        "scale (unclamped %.4f %%), mean %.5f %%\n",
        names[set].c_str(), 100.0 * e.max, 100.0 * e.max_unclamped, 100.0 * e.mean);
    EXPECT_LE(e.max, 0.01);
  }
}

TEST(FlightThrust, ClampsPerAxisThenLimitsTheNorm) {
  const float tmax = 6000.0f;
  {
    const float a[3] = {0.1f, -0.2f, 0.3f};
    const fl::ThrustCommand c = fl::action_to_thrust(a, tmax);
    EXPECT_FALSE(c.saturated);
    EXPECT_FLOAT_EQ(c.thrust_n[0], 600.0f);
    EXPECT_FLOAT_EQ(c.thrust_n[1], -1200.0f);
    EXPECT_FLOAT_EQ(c.thrust_n[2], 1800.0f);
  }
  {
    const float a[3] = {5.0f, 0.0f, 0.0f};  // clamp only
    const fl::ThrustCommand c = fl::action_to_thrust(a, tmax);
    EXPECT_TRUE(c.saturated);
    EXPECT_EQ(c.thrust_n[0], tmax);
  }
  Rng rng(3);
  for (int k = 0; k < 100000; ++k) {
    const float a[3] = {static_cast<float>(rng.uniform(-3, 3)), static_cast<float>(rng.uniform(-3, 3)),
                        static_cast<float>(rng.uniform(-3, 3))};
    const fl::ThrustCommand c = fl::action_to_thrust(a, tmax);
    const double n = std::sqrt(double{c.thrust_n[0]} * c.thrust_n[0] + double{c.thrust_n[1]} * c.thrust_n[1] +
                               double{c.thrust_n[2]} * c.thrust_n[2]);
    ASSERT_LE(n, double{tmax}) << k;
    double d[3];
    double dn = 0.0;
    for (int i = 0; i < 3; ++i) {
      d[i] = tmax * clamp1(a[i]);
      dn += d[i] * d[i];
    }
    dn = std::sqrt(dn);
    const double s = dn > tmax ? tmax / dn : 1.0;
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(c.thrust_n[i], d[i] * s, 1e-5 * tmax) << "direction kept, axis " << i;
    }
  }
  const float bad[3] = {std::nanf(""), 0.5f, INFINITY};
  const fl::ThrustCommand c = fl::action_to_thrust(bad, tmax);
  EXPECT_TRUE(c.nonfinite);
  EXPECT_EQ(c.thrust_n[0], 0.0f);
  EXPECT_EQ(c.thrust_n[2], 0.0f);
  const float minus_inf[3] = {0.5f, -INFINITY, 0.25f};  // the negative end alone
  const fl::ThrustCommand m = fl::action_to_thrust(minus_inf, tmax);
  EXPECT_TRUE(m.nonfinite);
  EXPECT_EQ(m.thrust_n[1], 0.0f);
  EXPECT_FLOAT_EQ(m.thrust_n[0], 0.5f * tmax);
  for (double r = 1.0; r <= 3.0; r += 0.001) {
    ASSERT_NEAR(fl::sqrt_1_to_3(r), std::sqrt(r), 1e-15);
  }
}

}  // namespace

// ---- per-frame standardisation (FrameNorm::kStandardise) -------------------------------

namespace {
std::unique_ptr<fl::WeightBlobF32> standardising_blob(std::uint64_t seed) {
  auto w = flight_test::random_blob(seed);
  w->norm.frame_norm = static_cast<std::uint32_t>(fl::FrameNorm::kStandardise);
  w->norm.image_offset = 0.0f;
  w->norm.image_scale = 1.0f;
  w->content_hash = fl::blob_hash(*w);
  return w;
}
}  // namespace

TEST(FrameNorm, RsqrtNewtonIsFloatAccurate) {
  double worst = 0.0;
  for (double x = 1.0 / 65536.0; x < 1.0e6; x *= 1.0137) {
    const double y = fl::rsqrt_newton(static_cast<float>(x));
    const double exact = 1.0 / std::sqrt(static_cast<double>(static_cast<float>(x)));
    worst = std::fmax(worst, std::fabs(y - exact) / exact);
  }
  std::printf("rsqrt_newton: max relative error %.3g\n", worst);
  EXPECT_LE(worst, 1.0e-6);
}

TEST(FrameNorm, StandardisedFrameHasZeroMeanUnitSpreadAndIgnoresGainAndOffset) {
  Rng rng(5);
  Obs o;
  random_obs(rng, o);
  fl::Normalisation n{};
  n.frame_norm = static_cast<std::uint32_t>(fl::FrameNorm::kStandardise);
  float z[fl::kImagePixels], zg[fl::kImagePixels];
  fl::normalise_frame(n, o.pixels, z);
  // Against the formula in double: (p - m) / sqrt(v + 2^-16).
  double m = 0.0, v = 0.0;
  for (float p : o.pixels) m += p;
  m /= fl::kImagePixels;
  for (float p : o.pixels) v += (p - m) * (p - m);
  v /= fl::kImagePixels;
  double worst_formula = 0.0, mean = 0.0;
  for (int i = 0; i < fl::kImagePixels; ++i) {
    worst_formula = std::fmax(worst_formula, std::fabs(z[i] - (o.pixels[i] - m) / std::sqrt(v + 1.0 / 65536.0)));
    mean += z[i];
  }
  EXPECT_LE(worst_formula, 1e-5);
  EXPECT_NEAR(mean / fl::kImagePixels, 0.0, 1e-6);
  // A camera with 0.7 x the gain and a dark offset: the same frame but for eps's share
  // (2^-16 against a pixel variance near 0.01: ~0.1 % of z).
  float dim[fl::kImagePixels];
  for (int i = 0; i < fl::kImagePixels; ++i) dim[i] = 0.02f + 0.7f * o.pixels[i];
  fl::normalise_frame(n, dim, zg);
  double worst = 0.0, zmax = 0.0;
  for (int i = 0; i < fl::kImagePixels; ++i) {
    worst = std::fmax(worst, std::fabs(zg[i] - z[i]));
    zmax = std::fmax(zmax, std::fabs(z[i]));
  }
  std::printf("frame variance %.4g: gain 0.7 + offset moves the standardised frame by %.3g (max |z| %.3g)\n", v, worst,
              zmax);
  EXPECT_LE(worst, 0.5 * (1.0 / 0.49 - 1.0) / 65536.0 / v * zmax + 1e-5);
  // Off: the pixels unchanged.
  fl::Normalisation off{};
  fl::normalise_frame(off, o.pixels, z);
  for (int i = 0; i < fl::kImagePixels; ++i) ASSERT_EQ(z[i], o.pixels[i]);
}

TEST(FrameNorm, FloatMatchesDoubleReferenceAndFixedIsBitExact) {
  auto w = standardising_blob(31);
  auto q = flight_test::quantised(*w);
  ASSERT_EQ(fl::validate_blob(*w), fl::InitStatus::kOk);
  ASSERT_EQ(fl::validate_blob(*q), fl::InitStatus::kOk);
  auto net = std::make_unique<Net<fl::ArithF32>>();
  auto netq = std::make_unique<Net<fl::ArithQ15>>();
  std::vector<double> h(fl::kGruHidden, 0.0);
  std::vector<std::int16_t> hq(fl::kGruHidden, 0);
  Rng rng(32);
  Obs o;
  double worst = 0.0;
  for (int step = 0; step < 200; ++step) {
    random_obs(rng, o);
    float a[3], aq[3];
    fl::policy_step<fl::ArithF32>(*w, o.pixels, o.alt, o.vz, o.ctx, net->state, net->scratch, a);
    const std::array<double, 3> r = flight_test::ref::policy(*w, o.pixels, o.alt, o.vz, o.ctx, h);
    for (std::size_t i = 0; i < 3; ++i)
      worst = std::fmax(worst, std::fabs(a[i] - r[i]) / std::fmax(std::fabs(r[i]), 1.0));
    fl::policy_step<fl::ArithQ15>(*q, o.pixels, o.alt, o.vz, o.ctx, netq->state, netq->scratch, aq);
    const std::array<std::int32_t, 3> rq = flight_test::refq::policy(*q, o.pixels, o.alt, o.vz, o.ctx, hq);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(netq->scratch.out[i], rq[static_cast<std::size_t>(i)]) << "step " << step;
  }
  EXPECT_LE(worst, 1.0e-5);
}

// The terminal altitude (weight format 7): tanh of the altitude about the target's height,
// fine there and bounded above it; scale 0 turns it off; the first altitude input is
// untouched by it.
TEST(PolicyInputs, TerminalAltitudeIsTanhAboutTheTargetHeight) {
  fl::Normalisation n{};
  n.image_scale = 1.0f;
  n.altitude_offset = 2000.0f;
  n.altitude_scale = 1.0f / 800.0f;
  n.vz_scale = 1.0f;
  n.terminal_offset = 1000.0f;
  n.terminal_scale = 1.0f / 50.0f;
  const fl::PolicyContext ctx{};
  float pixels[fl::kImagePixels] = {};
  float image_u[fl::kImagePixels];
  float u[fl::kVectorInputs];
  const auto terminal = [&](float alt) {
    fl::normalise_inputs(n, pixels, alt, -1.0f, ctx, image_u, u);
    return u[fl::kTerminalInput];
  };
  EXPECT_EQ(terminal(1000.0f), 0.0f);
  for (const float alt : {995.0f, 1001.0f, 1005.0f, 1020.0f, 1050.0f, 1100.0f}) {
    EXPECT_NEAR(terminal(alt), std::tanh((alt - 1000.0) / 50.0), 2e-6) << alt;
  }
  EXPECT_NEAR(terminal(1001.0f) - terminal(1000.0f), 0.02, 1e-5);  // 15 x the first input's 1/800
  EXPECT_EQ(terminal(3500.0f), 1.0f);
  EXPECT_FLOAT_EQ(u[0], (3500.0f - 2000.0f) / 800.0f);
  n.terminal_scale = 0.0f;
  for (const float alt : {0.0f, 1000.0f, 3500.0f}) EXPECT_EQ(terminal(alt), 0.0f) << alt;
}

TEST(FrameNorm, BlobWithUnknownFrameNormIsRefused) {
  auto w = standardising_blob(33);
  w->norm.frame_norm = 7;
  w->content_hash = fl::blob_hash(*w);
  EXPECT_EQ(fl::validate_blob(*w), fl::InitStatus::kBlobNormalisation);
}

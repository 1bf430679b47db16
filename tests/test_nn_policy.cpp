// The CNN-GRU policy: whole-network gradient in double against finite differences, the
// flight blob conversion, and agreement with the flight module's float policy_step()
// (flight/policy.hpp) on random weights over a sequence.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ground/nn/flight_blob.hpp"
#include "ground/nn/init.hpp"
#include "ground/nn/policy_net.hpp"
#include "nn_gradcheck.hpp"
#include "pinpoint/flight/arith.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/thrust.hpp"
#include "pinpoint/flight/policy.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;
using namespace pinpoint::nn::test;
namespace fl = pinpoint::flight;

TEST(NnPolicy, GradientMatchesFiniteDifferences) {
  Rng rng(31);
  PolicyNet<double> net(true, true);  // with the context inputs: every vec column
  init_policy(net, rng, InitGains{1.4142135623730951, 1.0, 1.0, 1.0});
  ParamList<double> ps;
  net.collect(ps);
  for (const auto& p : ps) {  // non-zero biases so that their gradients are exercised
    for (Eigen::Index i = 0; i < p.size; ++i) {
      p.value[i] += 0.05 * rng.normal();
    }
  }
  const int T = 5, B = 2;
  Mat<double> img(PolicyNet<double>::kPixels, T * B), vec(fl::kVectorInputs, T * B), h0(73, B), keep, G(3, T * B), dh0;
  fill_normal(img, rng, 1.0);
  fill_normal(vec, rng, 1.0);
  fill_normal(h0, rng, 0.3);
  fill_normal(G, rng, 1.0);
  keep = Mat<double>::Ones(T, B);
  keep(3, 1) = 0.0;
  auto loss = [&] { return (net.forward(img, vec, h0, keep, T, B).array() * G.array()).sum(); };
  zero_grads(ps);
  loss();
  net.backward(vec, G, &dh0);
  double worst = 0.0;
  for (const auto& p : ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss, 48);
    report(std::string("policy ") + p.name, r);
    EXPECT_LE(r.max_rel, 1e-6) << p.name;
    EXPECT_GT(r.checked - r.zeros, 0) << p.name;
    worst = std::max(worst, r.max_rel);
  }
  const auto rh = check_tensor(h0.data(), dh0.data(), h0.size(), loss, 48);
  report("policy h0", rh);
  EXPECT_LE(rh.max_rel, 1e-6);
  std::printf("[gradcheck] policy worst tensor max rel %.3e\n", worst);
}

// The feed-forward ablation (PolicyNet(false)): the same check over its parameters (the
// GRU's are not among them); its output ignores h0 and the step before.
TEST(NnPolicy, FeedForwardAblationGradientAndNoMemory) {
  Rng rng(37);
  PolicyNet<double> net(false);
  init_policy(net, rng, InitGains{1.4142135623730951, 1.0, 1.0, 1.0});
  ParamList<double> ps;
  net.collect(ps);
  bool has_ff = false;
  for (const auto& p : ps) {
    EXPECT_NE(std::string(p.name).rfind("gru", 0), 0u) << p.name;
    has_ff = has_ff || std::string(p.name).rfind("ff", 0) == 0;
    for (Eigen::Index i = 0; i < p.size; ++i) p.value[i] += 0.05 * rng.normal();
  }
  EXPECT_TRUE(has_ff);
  const int T = 4, B = 2;
  Mat<double> img(PolicyNet<double>::kPixels, T * B), vec(2, T * B), h0(73, B), G(3, T * B), dh0;
  fill_normal(img, rng, 1.0);
  fill_normal(vec, rng, 1.0);
  fill_normal(h0, rng, 0.3);
  fill_normal(G, rng, 1.0);
  const Mat<double> keep = Mat<double>::Ones(T, B);
  auto loss = [&] { return (net.forward(img, vec, h0, keep, T, B).array() * G.array()).sum(); };
  zero_grads(ps);
  loss();
  net.backward(vec, G, &dh0);
  for (const auto& p : ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss, 48);
    report(std::string("ff policy ") + p.name, r);
    EXPECT_LE(r.max_rel, 1e-6) << p.name;
  }
  EXPECT_EQ(dh0.rows(), 73);
  EXPECT_EQ(dh0.cols(), B);
  EXPECT_EQ(dh0.norm(), 0.0);
  // Every column depends on its own step only: the same frame gives the same action
  // whatever came before (the GRU net's output differs: its state carries along).
  Mat<double> same(PolicyNet<double>::kPixels, T * B), sv(2, T * B);
  for (int c = 0; c < T * B; ++c) {
    same.col(c) = img.col(0);
    sv.col(c) = vec.col(0);
  }
  const Mat<double> a = net.forward(same, sv, h0, keep, T, B);
  for (int c = 1; c < T * B; ++c) EXPECT_EQ(a.col(c), a.col(0)) << c;
  PolicyNet<double> gru;
  init_policy(gru, rng);
  const Mat<double> g = gru.forward(same, sv, h0, keep, T, B);
  EXPECT_NE(g.col(0), g.col(T - 1));
}

namespace {

void random_policy(PolicyNet<float>& net, uint64_t seed) {
  // Orthogonal weights (gain 1: a live network, neither saturated nor linear) plus
  // random biases, so every parameter position matters.
  Rng rng(seed);
  init_policy(net, rng, InitGains{1.0, 1.0, 1.0, 1.0});
  ParamList<float> ps;
  net.collect(ps);
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      p.value[i] += static_cast<float>(0.1 * rng.normal());
    }
  }
}

}  // namespace

TEST(NnPolicy, FlightBlobRoundTripAndValidates) {
  PolicyNet<float> net(true, true);
  random_policy(net, 7);
  static fl::WeightBlobF32 blob;
  const fl::Normalisation norm{0.4f, 4.0f, 2500.0f, 1.0f / 800.0f, -20.0f, 0.1f, 0u, 0.0f, 0.0f};
  to_flight_blob(net, norm, blob);
  EXPECT_EQ(fl::validate_blob(blob), fl::InitStatus::kOk);
  EXPECT_EQ(blob.conv2.weight[((3 * 4 + 2) * 3 + 1) * 3 + 0], net.conv2.W(3, (2 * 3 + 1) * 3 + 0));
  EXPECT_EQ(blob.gru_ih.weight[100 * 144 + 130], net.gru.W_ih(100, 130));
  EXPECT_EQ(blob.fc1.weight[29 * 73 + 72], net.fc1.W(29, 72));
  PolicyNet<float> back(true, true);
  ASSERT_TRUE(from_flight_blob(blob, back));
  PolicyNet<float> narrow;  // no context: the blob's context weights have no place
  EXPECT_FALSE(from_flight_blob(blob, narrow));
  ParamList<float> a, b;
  net.collect(a);
  back.collect(b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (Eigen::Index i = 0; i < a[k].size; ++i) {
      ASSERT_EQ(a[k].value[i], b[k].value[i]) << a[k].name << " " << i;
    }
  }
}

// A context as the executive gives it (policy.hpp): a command within Tmax, a sun above
// the horizon.
fl::PolicyContext random_context(Rng& rng) {
  fl::PolicyContext c{};
  for (float& v : c.prev_command) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  const double el = rng.uniform(0.1, 1.0), az = rng.uniform(0.0, 6.28);
  c.sun_dir[0] = static_cast<float>(std::cos(el) * std::cos(az));
  c.sun_dir[1] = static_cast<float>(std::cos(el) * std::sin(az));
  c.sun_dir[2] = static_cast<float>(std::sin(el));
  c.accel_residual = static_cast<float>(rng.uniform(-1.0, 1.0));
  return c;
}

TEST(NnPolicy, DeterministicForwardAgreesWithFlightPolicyStep) {
  PolicyNet<float> net(true, true);
  random_policy(net, 8);
  static fl::WeightBlobF32 blob;
  const fl::Normalisation norm{0.45f, 3.5f, 2400.0f, 1.0f / 700.0f, -25.0f, 0.08f, 0u, 0.0f, 0.0f};
  to_flight_blob(net, norm, blob);
  ASSERT_EQ(fl::validate_blob(blob), fl::InitStatus::kOk);

  constexpr int T = 40;
  constexpr int P = fl::kImagePixels;
  Rng rng(9);
  std::vector<std::vector<float>> pixels(T, std::vector<float>(P));
  std::vector<float> alt(T), vz(T);
  std::vector<fl::PolicyContext> ctx(T);
  Mat<float> img(P, T), vec(fl::kVectorInputs, T);
  for (int t = 0; t < T; ++t) {
    for (int i = 0; i < P; ++i) {  // a smooth pattern plus noise, in [0, 1]
      const double v = 0.5 + 0.3 * std::sin(0.3 * i + 0.2 * t) + 0.1 * rng.normal();
      pixels[t][i] = static_cast<float>(std::min(1.0, std::max(0.0, v)));
    }
    alt[t] = static_cast<float>(3300.0 - 20.0 * t + 5.0 * rng.normal());
    vz[t] = static_cast<float>(-25.0 + 2.0 * rng.normal());
    ctx[t] = random_context(rng);
    fl::normalise_inputs(norm, pixels[t].data(), alt[t], vz[t], ctx[t], img.col(t).data(), vec.col(t).data());
  }
  const Mat<float> h0 = Mat<float>::Zero(73, 1);
  const Mat<float> keep = Mat<float>::Ones(T, 1);
  const Mat<float> mean = net.forward(img, vec, h0, keep, T, 1);

  static fl::PolicyState<fl::ArithF32> state;
  static fl::PolicyScratch<fl::ArithF32> scratch;
  fl::policy_reset(state);
  fl::policy_clear_scratch(scratch);
  double max_err = 0.0, max_h_err = 0.0, max_abs_action = 0.0;
  for (int t = 0; t < T; ++t) {
    float action[3];
    fl::policy_step<fl::ArithF32>(blob, pixels[t].data(), alt[t], vz[t], ctx[t], state, scratch, action);
    for (int i = 0; i < 3; ++i) {
      max_err = std::max(max_err, std::fabs(double{action[i]} - double{mean(i, t)}));
      max_abs_action = std::max(max_abs_action, std::fabs(double{action[i]}));
    }
    for (int i = 0; i < 73; ++i) {
      max_h_err = std::max(max_h_err, std::fabs(double{state.h[i]} - double{net.hidden()(i, t)}));
    }
  }
  std::printf(
      "[flight-vs-trainer] %d steps: max |action diff| %.3e (max |action| %.3f), "
      "max |h diff| %.3e\n",
      T, max_err, max_abs_action, max_h_err);
  EXPECT_LE(max_err, 1e-5);
  EXPECT_LE(max_h_err, 1e-5);
  EXPECT_GT(max_abs_action, 0.05);  // a live network, not a trivially zero output
}

TEST(NnPolicy, FlightAgreementTestDetectsALayoutError) {
  // Transposing one conv tap (kx <-> ky) in the blob must break the agreement.
  PolicyNet<float> net;
  random_policy(net, 10);
  static fl::WeightBlobF32 blob;
  const fl::Normalisation norm{0.5f, 3.0f, 2400.0f, 1.0f / 700.0f, -25.0f, 0.08f, 0u, 0.0f, 0.0f};
  to_flight_blob(net, norm, blob);
  std::swap(blob.conv1.weight[1], blob.conv1.weight[3]);
  std::vector<float> px(fl::kImagePixels);
  Rng rng(2);
  for (float& v : px) v = static_cast<float>(rng.uniform());
  Mat<float> img(fl::kImagePixels, 1), vec(fl::kVectorInputs, 1);
  const fl::PolicyContext ctx{};
  fl::normalise_inputs(norm, px.data(), 3000.0f, -20.0f, ctx, img.data(), vec.data());
  const Mat<float> mean = net.forward(img, vec, Mat<float>::Zero(73, 1), Mat<float>::Ones(1, 1), 1, 1);
  static fl::PolicyState<fl::ArithF32> state;
  static fl::PolicyScratch<fl::ArithF32> scratch;
  fl::policy_reset(state);
  fl::policy_clear_scratch(scratch);
  float action[3];
  fl::policy_step<fl::ArithF32>(blob, px.data(), 3000.0f, -20.0f, ctx, state, scratch, action);
  double err = 0.0;
  for (int i = 0; i < 3; ++i) err = std::max(err, std::fabs(double{action[i]} - mean(i, 0)));
  EXPECT_GT(err, 1e-4);
}

TEST(NnPolicy, DeterministicForwardAgreesWithFlightExecutiveStep) {
  // The whole flight path: init() validates the blob, step() checks the inputs, runs the
  // network on its context (the command it output the step before, the frame's sun, the
  // acceleration residual) and maps the action to thrust (thrust.hpp); the trainer stepped
  // with the same context (its previous command through the same action_to_thrust, the
  // residual from the same altimeter) must give the same command.
  PolicyNet<float> net(true, true, true);
  random_policy(net, 12);
  static fl::WeightBlobF32 blob;
  const fl::Normalisation norm{0.45f, 3.5f, 2400.0f, 1.0f / 700.0f, -25.0f, 0.08f, 0u, 0.0f, 0.0f};
  to_flight_blob(net, norm, blob);
  static fl::GuidanceF32 g;
  const fl::FlightConfig config{};
  ASSERT_EQ(fl::init(g, config, blob), fl::InitStatus::kOk);
  fl::reset(g);

  constexpr int T = 30;
  constexpr int P = fl::kImagePixels;
  Rng rng(13);
  static fl::FlightCameraFrame frame;
  Mat<float> img(P, 1), vec(fl::kVectorInputs, 1), h = Mat<float>::Zero(73, 1);
  float prev_n[3] = {0.0f, 0.0f, 0.0f};
  const fl::AccelModel model = fl::accel_model(config);
  fl::AccelContext accel{};
  fl::accel_context_reset(accel, model);
  double max_err = 0.0, max_cmd = 0.0, max_residual = 0.0;
  for (int t = 0; t < T; ++t) {
    frame.t_us = static_cast<fl::TimeUs>(t) * config.period_us;
    for (int i = 0; i < P; ++i) {
      const double v = 0.5 + 0.3 * std::sin(0.25 * i + 0.3 * t) + 0.05 * rng.normal();
      frame.pixels[i] = static_cast<float>(std::min(0.99, std::max(0.0, v)));
    }
    const fl::PolicyContext sun = random_context(rng);
    for (int i = 0; i < 3; ++i) frame.sun_dir[i] = sun.sun_dir[i];
    const fl::FlightAltimeterSample alt{static_cast<float>(3200.0 - 15.0 * t),
                                        static_cast<float>(-22.0 + 0.4 * std::sin(0.7 * t)), true};
    const float residual = fl::accel_context_step(accel, model, prev_n, true, alt.vertical_velocity_mps);
    max_residual = std::max(max_residual, std::fabs(double{residual}));
    const fl::PolicyContext ctx = fl::policy_context(prev_n, config.tmax_n, frame.sun_dir, residual);
    fl::normalise_inputs(norm, frame.pixels, alt.altitude_m, alt.vertical_velocity_mps, ctx, img.data(), vec.data());
    const Mat<float> mean = net.forward(img, vec, h, Mat<float>::Ones(1, 1), 1, 1);
    h = net.hidden();
    const float a[3] = {mean(0, 0), mean(1, 0), mean(2, 0)};
    const fl::ThrustCommand ref = fl::action_to_thrust(a, config.tmax_n);
    const fl::StepOutput o = fl::step(g, &frame, alt, frame.t_us);
    ASSERT_NE(o.status & fl::kStatusInferred, 0u) << "step " << t << " status " << o.status;
    for (int i = 0; i < 3; ++i) {
      max_err = std::max(max_err, std::fabs(double{o.thrust_n[i]} - ref.thrust_n[i]) / config.tmax_n);
      max_cmd = std::max(max_cmd, std::fabs(double{ref.thrust_n[i]}) / config.tmax_n);
      prev_n[i] = ref.thrust_n[i];
    }
  }
  std::printf("[flight-executive-vs-trainer] %d steps: max |thrust diff| / Tmax %.3e\n", T, max_err);
  EXPECT_LE(max_err, 1e-5);
  EXPECT_GT(max_cmd, 0.05);       // the context carried real commands
  EXPECT_GT(max_residual, 0.05);  // and a real residual
}

TEST(NnPolicy, NetworkWithoutContextFliesTheSameWhateverTheContext) {
  // A network trained before the context (vector branch 2 -> 16) is exported with zero
  // context columns: the flight module's outputs must not depend on the context, bit for
  // bit, in float and fixed point (the promise that lets old policies fly format 4).
  PolicyNet<float> net;
  random_policy(net, 21);
  static fl::WeightBlobF32 blob;
  static fl::WeightBlobQ15 q;
  const fl::Normalisation norm{0.45f, 3.5f, 2400.0f, 1.0f / 700.0f, -25.0f, 0.08f, 0u, 0.0f, 0.0f};
  to_flight_blob(net, norm, blob);
  fl::quantise_blob(blob, q);
  static fl::PolicyState<fl::ArithF32> s0, s1;
  static fl::PolicyState<fl::ArithQ15> q0, q1;
  static fl::PolicyScratch<fl::ArithF32> scratch;
  static fl::PolicyScratch<fl::ArithQ15> qscratch;
  fl::policy_reset(s0);
  fl::policy_reset(s1);
  fl::policy_reset(q0);
  fl::policy_reset(q1);
  fl::policy_clear_scratch(scratch);
  fl::policy_clear_scratch(qscratch);
  Rng rng(22);
  std::vector<float> px(fl::kImagePixels);
  const fl::PolicyContext none{};
  for (int t = 0; t < 20; ++t) {
    for (float& v : px) v = static_cast<float>(rng.uniform());
    const fl::PolicyContext ctx = random_context(rng);
    float a0[3], a1[3], b0[3], b1[3];
    fl::policy_step<fl::ArithF32>(blob, px.data(), 2000.0f, -15.0f, none, s0, scratch, a0);
    fl::policy_step<fl::ArithF32>(blob, px.data(), 2000.0f, -15.0f, ctx, s1, scratch, a1);
    fl::policy_step<fl::ArithQ15>(q, px.data(), 2000.0f, -15.0f, none, q0, qscratch, b0);
    fl::policy_step<fl::ArithQ15>(q, px.data(), 2000.0f, -15.0f, ctx, q1, qscratch, b1);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(a0[i], a1[i]) << "float, step " << t;
      ASSERT_EQ(b0[i], b1[i]) << "fixed, step " << t;
    }
  }
  // And the trainer's own forward, which reads only the two altimeter rows.
  Mat<float> img(fl::kImagePixels, 1), vec(fl::kVectorInputs, 1);
  fl::normalise_inputs(norm, px.data(), 2000.0f, -15.0f, random_context(rng), img.data(), vec.data());
  const Mat<float> m1 = net.forward(img, vec, Mat<float>::Zero(73, 1), Mat<float>::Ones(1, 1), 1, 1);
  vec.bottomRows(fl::kContextInputs).setZero();
  const Mat<float> m0 = net.forward(img, vec, Mat<float>::Zero(73, 1), Mat<float>::Ones(1, 1), 1, 1);
  EXPECT_EQ(m0, m1);
}

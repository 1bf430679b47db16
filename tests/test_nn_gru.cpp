// GRU: PyTorch's equations step by step, hidden-state resets (done masks), and BPTT
// against finite differences in double over short and 60-step unrolls.
#include <gtest/gtest.h>

#include "ground/nn/gru.hpp"
#include "nn_gradcheck.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;
using namespace pinpoint::nn::test;

namespace {

constexpr double kTol = 1e-6;

double sig(double x) { return 1.0 / (1.0 + std::exp(-x)); }

struct GruCase {
  int in, H, T, B;
  Gru<double> gru;
  Mat<double> x, h0, keep, G, hout, dx, dh0;
  GruCase(int in_, int H_, int T_, int B_, uint64_t seed, double wscale)
      : in(in_), H(H_), T(T_), B(B_), gru(in_, H_, "gru") {
    Rng rng(seed);
    ParamList<double> ps;
    gru.collect(ps);
    fill_params(ps, rng, wscale);
    x.resize(in, T * B);
    h0.resize(H, B);
    G.resize(H, T * B);
    hout.resize(H, T * B);
    fill_normal(x, rng, 1.0);
    fill_normal(h0, rng, 0.5);
    fill_normal(G, rng, 1.0);
    keep = Mat<double>::Ones(T, B);
  }
  double loss() {
    gru.forward(x, h0, keep, T, B, hout);
    return (hout.array() * G.array()).sum();
  }
  void grads() {
    ParamList<double> ps;
    gru.collect(ps);
    zero_grads(ps);
    loss();
    gru.backward(x, G, &dx, &dh0);
  }
};

}  // namespace

TEST(NnGru, ForwardFollowsPytorchEquations) {
  GruCase c(5, 4, 3, 2, 1, 0.5);
  c.loss();
  const int H = c.H;
  for (int b = 0; b < c.B; ++b) {
    Vec<double> h = c.h0.col(b);
    for (int t = 0; t < c.T; ++t) {
      const Vec<double> gi = c.gru.W_ih * c.x.col(t * c.B + b) + c.gru.b_ih;
      const Vec<double> gh = c.gru.W_hh * h + c.gru.b_hh;
      Vec<double> hn(H);
      for (int i = 0; i < H; ++i) {
        const double r = sig(gi[i] + gh[i]);
        const double z = sig(gi[H + i] + gh[H + i]);
        const double n = std::tanh(gi[2 * H + i] + r * gh[2 * H + i]);
        hn[i] = (1 - z) * n + z * h[i];
      }
      h = hn;
      for (int i = 0; i < H; ++i) {
        EXPECT_NEAR(c.hout(i, t * c.B + b), h[i], 1e-12);
      }
    }
  }
}

TEST(NnGru, ResetMaskStartsFromZeroState) {
  GruCase c(5, 4, 6, 2, 2, 0.5);
  c.keep(3, 1) = 0.0;  // sequence 1: an episode starts at step 3
  c.loss();
  const Mat<double> full = c.hout;
  // The same inputs from step 3 on, from a zero state, give the same outputs.
  GruCase d(5, 4, 3, 1, 2, 0.5);
  d.gru = c.gru;
  for (int t = 0; t < 3; ++t) {
    d.x.col(t) = c.x.col((3 + t) * 2 + 1);
  }
  d.h0.setZero();
  d.loss();
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(full(i, (3 + t) * 2 + 1), d.hout(i, t), 1e-14);
    }
  }
  // Sequence 0 was not reset: it differs from a zero-state run.
  EXPECT_GT((full.col(3 * 2) - full.col(3 * 2 + 1)).norm(), 1e-3);
}

TEST(NnGru, BpttGradientMatchesFiniteDifferences) {
  GruCase c(6, 5, 7, 3, 3, 0.6);
  c.keep(4, 0) = 0.0;
  c.keep(0, 2) = 0.0;  // fresh episode at the window start
  c.grads();
  auto loss = [&] { return c.loss(); };
  ParamList<double> ps;
  c.gru.collect(ps);
  for (const auto& p : ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss);
    report(std::string("gru ") + p.name, r);
    EXPECT_LE(r.max_rel, kTol) << p.name;
  }
  const auto rx = check_tensor(c.x.data(), c.dx.data(), c.x.size(), loss);
  const auto rh = check_tensor(c.h0.data(), c.dh0.data(), c.h0.size(), loss);
  report("gru x", rx);
  report("gru h0", rh);
  EXPECT_LE(rx.max_rel, kTol);
  EXPECT_LE(rh.max_rel, kTol);
  EXPECT_LE(rh.max_abs, 1e-9);
  // Reset sequence 2 at t = 0: h0 of that sequence gets no gradient.
  EXPECT_EQ(c.dh0.col(2).norm(), 0.0);
  EXPECT_EQ(rh.zeros, 5);
}

TEST(NnGru, Bptt60StepUnrollMatchesFiniteDifferences) {
  // The policy's dimensions: 144 inputs, 73 hidden, 60 steps, 2 sequences; a strided
  // subset of every tensor is checked (all of h0).
  GruCase c(144, 73, 60, 2, 4, 0.15);
  c.keep(37, 1) = 0.0;
  c.grads();
  auto loss = [&] { return c.loss(); };
  ParamList<double> ps;
  c.gru.collect(ps);
  // h = 1e-3: the loss sums 73 x 120 outputs, so its roundoff (~eps |L| / h) would swamp
  // the small gradients of early states at h = 1e-4; the 5-point stencil's truncation
  // error (h^4) stays far below.
  constexpr double h = 1e-3;
  for (const auto& p : ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss, 60, h);
    report(std::string("gru60 ") + p.name, r);
    EXPECT_LE(r.max_rel, kTol) << p.name;
  }
  const auto rx = check_tensor(c.x.data(), c.dx.data(), c.x.size(), loss, 60, h);
  const auto rh = check_tensor(c.h0.data(), c.dh0.data(), c.h0.size(), loss, 1 << 30, h);
  report("gru60 x", rx);
  report("gru60 h0", rh);
  EXPECT_LE(rx.max_rel, kTol);
  EXPECT_LE(rh.max_rel, kTol);
}

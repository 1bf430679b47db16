// Dense, Conv3x3 and Mlp (critic): forward against direct formulas, backward against
// finite differences in double (relative error <= 1e-6), and a check that the checker
// catches a wrong gradient.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "ground/nn/conv.hpp"
#include "ground/nn/dense.hpp"
#include "ground/nn/mlp.hpp"
#include "nn_gradcheck.hpp"

using namespace pinpoint;
using namespace pinpoint::nn;
using namespace pinpoint::nn::test;

namespace {

constexpr double kTol = 1e-6;

// Loss sum(G .* y): dL/dy = G.
double weighted_sum(const Mat<double>& y, const Mat<double>& G) { return (y.array() * G.array()).sum(); }

void check_dense(Activation act, const char* label) {
  Rng rng(11);
  Dense<double> d(7, 5, act, "d");
  fill_normal(d.W, rng, 0.5);
  fill_normal(d.b, rng, 0.3);
  Mat<double> x(7, 6), G(5, 6), y(5, 6), dx;
  fill_normal(x, rng, 1.0);
  fill_normal(G, rng, 1.0);
  d.forward(x, y);
  d.dW.setZero();
  d.db.setZero();
  d.backward(x, y, G, &dx);
  auto loss = [&] {
    Mat<double> yy(5, 6);
    d.forward(x, yy);
    return weighted_sum(yy, G);
  };
  const auto rw = check_tensor(d.W.data(), d.dW.data(), d.W.size(), loss);
  const auto rb = check_tensor(d.b.data(), d.db.data(), d.b.size(), loss);
  const auto rx = check_tensor(x.data(), dx.data(), x.size(), loss);
  report(std::string(label) + " W", rw);
  report(std::string(label) + " b", rb);
  report(std::string(label) + " x", rx);
  EXPECT_LE(rw.max_rel, kTol);
  EXPECT_LE(rb.max_rel, kTol);
  EXPECT_LE(rx.max_rel, kTol);
}

void check_conv(int in_c, int hw, int out_c, int stride, int N = 3) {
  Rng rng(static_cast<uint64_t>(100 + stride * 10 + in_c));
  Conv3x3<double> c(in_c, hw, hw, out_c, stride, "c");
  fill_normal(c.W, rng, 0.4);
  fill_normal(c.b, rng, 0.2);
  Mat<double> x(c.in_size(), N), G(c.out_size(), N), y(c.out_size(), N), dx;
  fill_normal(x, rng, 1.0);
  fill_normal(G, rng, 1.0);
  c.forward(x, y);
  c.backward(y, G, &dx);
  auto loss = [&] {
    Mat<double> yy(c.out_size(), N);
    c.forward(x, yy);
    return weighted_sum(yy, G);
  };
  const std::string label = "conv s" + std::to_string(stride) + " in" + std::to_string(in_c);
  const auto rw = check_tensor(c.W.data(), c.dW.data(), c.W.size(), loss);
  const auto rb = check_tensor(c.b.data(), c.db.data(), c.b.size(), loss);
  const auto rx = check_tensor(x.data(), dx.data(), x.size(), loss);
  report(label + " W", rw);
  report(label + " b", rb);
  report(label + " x", rx);
  EXPECT_LE(rw.max_rel, kTol);
  EXPECT_LE(rb.max_rel, kTol);
  EXPECT_LE(rx.max_rel, kTol);
}

}  // namespace

TEST(NnDense, TanhGradientMatchesFiniteDifferences) { check_dense(Activation::kTanh, "dense tanh"); }
TEST(NnDense, LinearGradientMatchesFiniteDifferences) { check_dense(Activation::kLinear, "dense linear"); }

TEST(NnConv, ForwardMatchesDirectSamePaddingConvolution) {
  for (int stride : {1, 2}) {
    Rng rng(5);
    Conv3x3<double> c(3, 6, 6, 2, stride, "c");
    fill_normal(c.W, rng, 0.5);
    fill_normal(c.b, rng, 0.5);
    Mat<double> x(c.in_size(), 2), y(c.out_size(), 2);
    fill_normal(x, rng, 1.0);
    c.forward(x, y);
    ASSERT_EQ(c.out_h, stride == 1 ? 6 : 3);
    for (int n = 0; n < 2; ++n) {
      for (int co = 0; co < 2; ++co) {
        for (int oy = 0; oy < c.out_h; ++oy) {
          for (int ox = 0; ox < c.out_w; ++ox) {
            double acc = c.b[co];
            for (int ci = 0; ci < 3; ++ci) {
              for (int ky = 0; ky < 3; ++ky) {
                for (int kx = 0; kx < 3; ++kx) {
                  const int iy = oy * stride + ky - 1;
                  const int ix = ox * stride + kx - 1;
                  if (iy < 0 || iy >= 6 || ix < 0 || ix >= 6) continue;
                  acc += c.W(co, (ci * 3 + ky) * 3 + kx) * x((ci * 6 + iy) * 6 + ix, n);
                }
              }
            }
            EXPECT_NEAR(y((co * c.out_h + oy) * c.out_w + ox, n), std::tanh(acc), 1e-12);
          }
        }
      }
    }
  }
}

TEST(NnConv, Stride1GradientMatchesFiniteDifferences) { check_conv(1, 8, 4, 1); }
TEST(NnConv, Stride1MultiChannelGradientMatchesFiniteDifferences) { check_conv(4, 4, 8, 1); }
TEST(NnConv, Stride2GradientMatchesFiniteDifferences) { check_conv(4, 8, 4, 2); }
TEST(NnConv, Stride2OddSizeGradientMatchesFiniteDifferences) { check_conv(2, 5, 3, 2); }
// Two blocks of samples, the second partly filled (conv.hpp computes kConvBlock at a time).
TEST(NnConv, SeveralSampleBlocksGradientMatchesFiniteDifferences) { check_conv(2, 5, 5, 2, kConvBlock + 3); }

TEST(NnConv, EverySampleIsComputedAloneWhateverItsBlock) {
  // 19 samples = 2 full blocks + 3 lanes: each output column must carry exactly the bits
  // of that sample convolved on its own (no lane leaks into another, padding included).
  Rng rng(8);
  Conv3x3<float> c(4, 8, 8, 8, 1, "c");
  for (Eigen::Index i = 0; i < c.W.size(); ++i) c.W.data()[i] = static_cast<float>(0.3 * rng.normal());
  for (Eigen::Index i = 0; i < c.b.size(); ++i) c.b[i] = static_cast<float>(0.2 * rng.normal());
  const int N = 2 * kConvBlock + 3;
  Mat<float> x(c.in_size(), N), y(c.out_size(), N), y1(c.out_size(), 1);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  c.forward(x, y);
  for (int n = 0; n < N; ++n) {
    c.forward(x.col(n), y1);
    for (int f = 0; f < c.out_size(); ++f) ASSERT_EQ(y(f, n), y1(f, 0)) << "sample " << n << " feature " << f;
  }
}

TEST(NnMlp, CriticGradientMatchesFiniteDifferences) {
  Rng rng(21);
  Mlp<double> critic({5, 60, 17, 5, 1}, "critic");
  ParamList<double> ps;
  critic.collect(ps);
  fill_params(ps, rng, 0.3);
  Mat<double> x(5, 8), G(1, 8), dx;
  fill_normal(x, rng, 1.0);
  fill_normal(G, rng, 1.0);
  critic.forward(x);
  zero_grads(ps);
  critic.backward(x, G, &dx);
  auto loss = [&] { return weighted_sum(critic.forward(x), G); };
  for (const auto& p : ps) {
    const auto r = check_tensor(p.value, p.grad, p.size, loss);
    report(std::string("critic ") + p.name, r);
    EXPECT_LE(r.max_rel, kTol) << p.name;
  }
  const auto rx = check_tensor(x.data(), dx.data(), x.size(), loss);
  report("critic x", rx);
  EXPECT_LE(rx.max_rel, kTol);
}

TEST(NnGradCheck, CatchesAWrongGradient) {
  Rng rng(3);
  Conv3x3<double> c(2, 4, 4, 2, 2, "c");
  fill_normal(c.W, rng, 0.4);
  Mat<double> x(c.in_size(), 2), G(c.out_size(), 2), y(c.out_size(), 2);
  fill_normal(x, rng, 1.0);
  fill_normal(G, rng, 1.0);
  c.forward(x, y);
  c.backward(y, G, nullptr);
  c.dW(1, 5) *= 1.0 + 1e-5;  // a 1e-5 relative error in one entry
  auto loss = [&] {
    Mat<double> yy(c.out_size(), 2);
    c.forward(x, yy);
    return weighted_sum(yy, G);
  };
  const auto r = check_tensor(c.W.data(), c.dW.data(), c.W.size(), loss);
  EXPECT_GT(r.max_rel, 1e-6);
  EXPECT_EQ(r.worst, 5 * 2 + 1);
}

TEST(NnActivation, VectorisedTanhIsBitIdenticalToFlightTanh) {
  // Every float in [-12, 12] on a fine grid plus the special points: same bits.
  std::vector<float> xs;
  for (int i = -1200000; i <= 1200000; ++i) {
    xs.push_back(static_cast<float>(i) * 1e-5f);
  }
  for (float v : {0.0f, -0.0f, 4.0e-4f, -4.0e-4f, 3.9999e-4f, 9.0f, -9.0f, 1e-30f, 50.0f, -50.0f}) {
    xs.push_back(v);
  }
  std::vector<float> t = xs, s = xs;
  Act<float>::tanh_n(t.data(), static_cast<long>(t.size()));
  Act<float>::sigmoid_n(s.data(), static_cast<long>(s.size()));
  long mismatches = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const float ft = pinpoint::flight::tanh_f32(xs[i]);
    const float fs = pinpoint::flight::sigmoid_f32(xs[i]);
    if (std::memcmp(&ft, &t[i], sizeof(float)) != 0 || std::memcmp(&fs, &s[i], sizeof(float)) != 0) {
      if (mismatches++ == 0) {
        ADD_FAILURE() << "first mismatch at x = " << xs[i] << ": " << t[i] << " vs " << ft;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

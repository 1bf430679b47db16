// tests/flight_reference.hpp - plain, obviously-correct references for the flight module.
//
// ref::  double precision, straightforward loops over unpadded CHW tensors, bounds tested
//        per tap (PyTorch Conv2d(k=3, padding=1) semantics), std::tanh / std::exp.
// refq:: the fixed-point network written as plain integer loops (unpadded tensors, bounds
//        tests per tap) over the fixed_point.hpp primitives, which test_flight_fixed_point
//        checks against exact arithmetic on their own.
// Also: a seeded filler for random float weight blobs and random inputs (test-only).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "pinpoint/flight/activations_q15.hpp"
#include "pinpoint/flight/fixed_point.hpp"
#include "pinpoint/flight/policy.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "pinpoint/flight/weights.hpp"

namespace flight_test {

namespace fl = pinpoint::flight;
namespace fx = pinpoint::flight::fx;

// ---- seeded randomness (splitmix64) ----------------------------------------------------
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : x_(seed) {}
  std::uint64_t next() {
    x_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = x_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {  // [lo, hi]
    return lo + static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::uint64_t x_;
};

// A random float blob: weights/biases uniform in +-gain / sqrt(fan_in), finalised.
inline std::unique_ptr<fl::WeightBlobF32> random_blob(std::uint64_t seed, double gain = 1.0) {
  auto b = std::make_unique<fl::WeightBlobF32>();
  Rng rng(seed);
  b->norm = fl::Normalisation{0.5f, 4.0f, 2000.0f, 0.001f, -25.0f, 0.05f, 0u, 1000.0f, 0.01f};
  auto fill = [&rng, gain](auto& layer, int fan_in) {
    const double bound = gain / std::sqrt(static_cast<double>(fan_in));
    for (int i = 0; i < layer.kWeights; ++i) {
      layer.weight[i] = static_cast<float>(rng.uniform(-bound, bound));
    }
    for (int i = 0; i < layer.kBiases; ++i) {
      layer.bias[i] = static_cast<float>(rng.uniform(-bound, bound));
    }
  };
  fill(b->conv1, fl::Conv1::kFanIn);
  fill(b->conv2, fl::Conv2::kFanIn);
  fill(b->conv3, fl::Conv3::kFanIn);
  fill(b->conv4, fl::Conv4::kFanIn);
  fill(b->vec, fl::VecFc::kFanIn);
  fill(b->gru_ih, fl::Gru::kHidden);
  fill(b->gru_hh, fl::Gru::kHidden);
  fill(b->fc1, fl::Fc1::kFanIn);
  fill(b->fc2, fl::Fc2::kFanIn);
  fill(b->fc3, fl::Fc3::kFanIn);
  fill(b->est1, fl::Est1::kFanIn);  // after the policy's layers: those draw as before format 5
  fill(b->est2, fl::Est2::kFanIn);
  b->estimate = 1u;
  fl::finalise_blob(*b);
  return b;
}

inline std::unique_ptr<fl::WeightBlobQ15> quantised(const fl::WeightBlobF32& f) {
  auto q = std::make_unique<fl::WeightBlobQ15>();
  fl::quantise_blob(f, *q);
  return q;
}

// A random camera image: a random gradient, a few blobs and pixel noise, in [0, 1].
inline void random_image(Rng& rng, float* pixels) {
  const int n = fl::kImageSize;
  const double gx = rng.uniform(-0.03, 0.03);
  const double gy = rng.uniform(-0.03, 0.03);
  const double base = rng.uniform(0.2, 0.8);
  double bx[3];
  double by[3];
  double ba[3];
  for (int k = 0; k < 3; ++k) {
    bx[k] = rng.uniform(0, n);
    by[k] = rng.uniform(0, n);
    ba[k] = rng.uniform(-0.3, 0.3);
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      double v = base + gx * (x - n / 2) + gy * (y - n / 2) + rng.uniform(-0.05, 0.05);
      for (int k = 0; k < 3; ++k) {
        const double d2 = (x - bx[k]) * (x - bx[k]) + (y - by[k]) * (y - by[k]);
        v += ba[k] * std::exp(-d2 / 8.0);
      }
      v = v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
      pixels[y * n + x] = static_cast<float>(v);
    }
  }
}

// ---- double-precision reference ---------------------------------------------------------
namespace ref {

inline double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// PyTorch Conv2d(in_c, out_c, 3, stride, padding=1) + tanh on CHW tensors.
template <class Layer>
std::vector<double> conv3x3_tanh(const Layer& p, const std::vector<double>& in, int c, int h, int w, int out_c,
                                 int stride) {
  const int ho = (h + 2 - 3) / stride + 1;
  const int wo = (w + 2 - 3) / stride + 1;
  std::vector<double> out(static_cast<std::size_t>(out_c * ho * wo));
  for (int o = 0; o < out_c; ++o) {
    for (int oy = 0; oy < ho; ++oy) {
      for (int ox = 0; ox < wo; ++ox) {
        double s = p.bias[o];
        for (int ci = 0; ci < c; ++ci) {
          for (int ky = 0; ky < 3; ++ky) {
            for (int kx = 0; kx < 3; ++kx) {
              const int iy = oy * stride + ky - 1;
              const int ix = ox * stride + kx - 1;
              if (iy < 0 || iy >= h || ix < 0 || ix >= w) {
                continue;
              }
              s += double{p.weight[((o * c + ci) * 3 + ky) * 3 + kx]} *
                   in[static_cast<std::size_t>((ci * h + iy) * w + ix)];
            }
          }
        }
        out[static_cast<std::size_t>((o * ho + oy) * wo + ox)] = std::tanh(s);
      }
    }
  }
  return out;
}

template <class Layer>
std::vector<double> linear(const Layer& p, const std::vector<double>& in, int n_in, int n_out) {
  std::vector<double> out(static_cast<std::size_t>(n_out));
  for (int o = 0; o < n_out; ++o) {
    double s = p.bias[o];
    for (int i = 0; i < n_in; ++i) {
      s += double{p.weight[o * n_in + i]} * in[static_cast<std::size_t>(i)];
    }
    out[static_cast<std::size_t>(o)] = s;
  }
  return out;
}

inline std::vector<double> tanh_all(std::vector<double> v) {
  for (double& x : v) x = std::tanh(x);
  return v;
}

// PyTorch GRU cell; h updated in place.
template <class Ih, class Hh>
void gru(const Ih& ih, const Hh& hh, const std::vector<double>& x, std::vector<double>& h) {
  const int n_in = static_cast<int>(x.size());
  const int H = static_cast<int>(h.size());
  const std::vector<double> gi = linear(ih, x, n_in, 3 * H);
  const std::vector<double> gh = linear(hh, h, H, 3 * H);
  for (int i = 0; i < H; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double r = sigmoid(gi[u] + gh[u]);
    const double z = sigmoid(gi[u + H] + gh[u + H]);
    const double n = std::tanh(gi[u + 2 * H] + r * gh[u + 2 * H]);
    h[u] = (1.0 - z) * n + z * h[u];
  }
}

// The whole policy; h (73) carried by the caller.
inline std::array<double, 3> policy(const fl::WeightBlobF32& w, const float* pixels, float alt, float vz,
                                    const fl::PolicyContext& ctx, std::vector<double>& h) {
  const int n = fl::kImageSize;
  std::vector<double> img(static_cast<std::size_t>(n * n));
  // Frame standardisation in plain double (mean, variance, sqrt).
  double mean = 0.0, gain = 1.0;
  if (w.norm.frame_norm == static_cast<std::uint32_t>(fl::FrameNorm::kStandardise)) {
    for (int i = 0; i < n * n; ++i) mean += pixels[i];
    mean /= n * n;
    double var = 0.0;
    for (int i = 0; i < n * n; ++i) var += (pixels[i] - mean) * (pixels[i] - mean);
    gain = 1.0 / std::sqrt(var / (n * n) + 1.0 / 65536.0);
  }
  for (int i = 0; i < n * n; ++i) {
    img[static_cast<std::size_t>(i)] = ((double{pixels[i]} - mean) * gain - w.norm.image_offset) * w.norm.image_scale;
  }
  std::vector<double> a = conv3x3_tanh(w.conv1, img, 1, n, n, 4, 1);
  a = conv3x3_tanh(w.conv2, a, 4, n, n, 4, 2);
  a = conv3x3_tanh(w.conv3, a, 4, n / 2, n / 2, 8, 1);
  a = conv3x3_tanh(w.conv4, a, 8, n / 2, n / 2, 8, 2);
  std::vector<double> v = {(double{alt} - w.norm.altitude_offset) * w.norm.altitude_scale,
                           (double{vz} - w.norm.vz_offset) * w.norm.vz_scale};
  for (float c : ctx.prev_command) v.push_back(c);
  for (float c : ctx.sun_dir) v.push_back(c);
  v.push_back(ctx.accel_residual);
  v.push_back(std::tanh((double{alt} - w.norm.terminal_offset) * w.norm.terminal_scale));
  const std::vector<double> vf = tanh_all(linear(w.vec, v, fl::kVectorInputs, fl::kVectorFeatures));
  a.insert(a.end(), vf.begin(), vf.end());
  gru(w.gru_ih, w.gru_hh, a, h);
  std::vector<double> f = tanh_all(linear(w.fc1, h, fl::kGruHidden, fl::kFc1));
  f = tanh_all(linear(w.fc2, f, fl::kFc1, fl::kFc2));
  const std::vector<double> out = linear(w.fc3, f, fl::kFc2, 3);
  return {out[0], out[1], out[2]};
}

// The state read-out of h: r (m) then v (m/s).
inline std::array<double, 6> estimate(const fl::WeightBlobF32& w, const std::vector<double>& h) {
  const std::vector<double> e1 = tanh_all(linear(w.est1, h, fl::kGruHidden, fl::kEstimateHidden));
  const std::vector<double> e = linear(w.est2, e1, fl::kEstimateHidden, fl::kEstimateOutputs);
  std::array<double, 6> out{};
  for (int i = 0; i < 6; ++i)
    out[static_cast<std::size_t>(i)] =
        e[static_cast<std::size_t>(i)] * (i < 3 ? fl::kEstimatePosScaleM : fl::kEstimateVelScaleMps);
  return out;
}

}  // namespace ref

// ---- plain integer reference of the fixed path ------------------------------------------
namespace refq {

template <class Layer>
std::int32_t finish(const Layer& p, std::int64_t acc, int o, int input_frac) {
  const int acc_frac = p.q.weight_frac + input_frac;
  acc += static_cast<std::int64_t>(p.bias[o]) * (std::int64_t{1} << (acc_frac - p.q.bias_frac));
  return fx::saturate_i32(fx::rescale(acc, acc_frac, fx::kPreFrac));
}

template <class Layer>
std::vector<std::int16_t> conv3x3_tanh(const Layer& p, int input_frac, const std::vector<std::int16_t>& in, int c,
                                       int h, int w, int out_c, int stride) {
  const int ho = (h + 2 - 3) / stride + 1;
  const int wo = (w + 2 - 3) / stride + 1;
  std::vector<std::int16_t> out(static_cast<std::size_t>(out_c * ho * wo));
  for (int o = 0; o < out_c; ++o) {
    for (int oy = 0; oy < ho; ++oy) {
      for (int ox = 0; ox < wo; ++ox) {
        std::int64_t acc = 0;
        for (int ci = 0; ci < c; ++ci) {
          for (int ky = 0; ky < 3; ++ky) {
            for (int kx = 0; kx < 3; ++kx) {
              const int iy = oy * stride + ky - 1;
              const int ix = ox * stride + kx - 1;
              if (iy < 0 || iy >= h || ix < 0 || ix >= w) {
                continue;
              }
              acc += std::int64_t{p.weight[((o * c + ci) * 3 + ky) * 3 + kx]} *
                     in[static_cast<std::size_t>((ci * h + iy) * w + ix)];
            }
          }
        }
        out[static_cast<std::size_t>((o * ho + oy) * wo + ox)] = fx::tanh_q15(finish(p, acc, o, input_frac));
      }
    }
  }
  return out;
}

template <class Layer>
std::vector<std::int32_t> linear(const Layer& p, int input_frac, const std::vector<std::int16_t>& in, int n_in,
                                 int n_out) {
  std::vector<std::int32_t> out(static_cast<std::size_t>(n_out));
  for (int o = 0; o < n_out; ++o) {
    std::int64_t acc = 0;
    for (int i = 0; i < n_in; ++i) {
      acc += std::int64_t{p.weight[o * n_in + i]} * in[static_cast<std::size_t>(i)];
    }
    out[static_cast<std::size_t>(o)] = finish(p, acc, o, input_frac);
  }
  return out;
}

inline std::vector<std::int16_t> tanh_all(const std::vector<std::int32_t>& v) {
  std::vector<std::int16_t> out;
  for (std::int32_t x : v) out.push_back(fx::tanh_q15(x));
  return out;
}

template <class Ih, class Hh>
void gru(const Ih& ih, const Hh& hh, const std::vector<std::int16_t>& x, std::vector<std::int16_t>& h) {
  const int n_in = static_cast<int>(x.size());
  const int H = static_cast<int>(h.size());
  const std::vector<std::int32_t> gi = linear(ih, fx::kActFrac, x, n_in, 3 * H);
  const std::vector<std::int32_t> gh = linear(hh, fx::kActFrac, h, H, 3 * H);
  for (int i = 0; i < H; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const std::int16_t r = fx::sigmoid_q15(fx::saturate_i32(std::int64_t{gi[u]} + gh[u]));
    const std::int16_t z = fx::sigmoid_q15(fx::saturate_i32(std::int64_t{gi[u + H]} + gh[u + H]));
    const std::int32_t rg = fx::saturate_i32(fx::rounding_shift_right(std::int64_t{r} * gh[u + 2 * H], fx::kActFrac));
    const std::int16_t n = fx::tanh_q15(fx::saturate_i32(std::int64_t{gi[u + 2 * H]} + rg));
    const std::int64_t zd = fx::rounding_shift_right(std::int64_t{z} * (h[u] - n), fx::kActFrac);
    h[u] = fx::saturate_i16(n + zd);
  }
}

// The whole fixed policy; returns the Q15.16 action.
inline std::array<std::int32_t, 3> policy(const fl::WeightBlobQ15& w, const float* pixels, float alt, float vz,
                                          const fl::PolicyContext& ctx, std::vector<std::int16_t>& h) {
  const int n = fl::kImageSize;
  std::vector<std::int16_t> img(static_cast<std::size_t>(n * n));
  // The float stage before quantisation is the flight module's own (its frame
  // normalisation is checked against the double one in test_flight_policy).
  std::vector<float> frame(static_cast<std::size_t>(n * n));
  fl::normalise_frame(w.norm, pixels, frame.data());
  for (int i = 0; i < n * n; ++i) {
    img[static_cast<std::size_t>(i)] =
        fx::quantise_input((frame[static_cast<std::size_t>(i)] - w.norm.image_offset) * w.norm.image_scale);
  }
  std::vector<std::int16_t> a = conv3x3_tanh(w.conv1, fx::kInputFrac, img, 1, n, n, 4, 1);
  a = conv3x3_tanh(w.conv2, fx::kActFrac, a, 4, n, n, 4, 2);
  a = conv3x3_tanh(w.conv3, fx::kActFrac, a, 4, n / 2, n / 2, 8, 1);
  a = conv3x3_tanh(w.conv4, fx::kActFrac, a, 8, n / 2, n / 2, 8, 2);
  std::vector<std::int16_t> v = {fx::quantise_input((alt - w.norm.altitude_offset) * w.norm.altitude_scale),
                                 fx::quantise_input((vz - w.norm.vz_offset) * w.norm.vz_scale)};
  for (float c : ctx.prev_command) v.push_back(fx::quantise_input(c));
  for (float c : ctx.sun_dir) v.push_back(fx::quantise_input(c));
  v.push_back(fx::quantise_input(ctx.accel_residual));
  // The terminal altitude through the flight module's own tanh, as the ICD specifies it.
  v.push_back(fx::quantise_input(fl::tanh_f32((alt - w.norm.terminal_offset) * w.norm.terminal_scale)));
  const std::vector<std::int16_t> vf =
      tanh_all(linear(w.vec, fx::kInputFrac, v, fl::kVectorInputs, fl::kVectorFeatures));
  a.insert(a.end(), vf.begin(), vf.end());
  gru(w.gru_ih, w.gru_hh, a, h);
  std::vector<std::int16_t> f = tanh_all(linear(w.fc1, fx::kActFrac, h, fl::kGruHidden, fl::kFc1));
  f = tanh_all(linear(w.fc2, fx::kActFrac, f, fl::kFc1, fl::kFc2));
  const std::vector<std::int32_t> out = linear(w.fc3, fx::kActFrac, f, fl::kFc2, 3);
  return {out[0], out[1], out[2]};
}

// The state read-out of h: the six pre-activations (the flight scales them).
inline std::vector<std::int32_t> estimate(const fl::WeightBlobQ15& w, const std::vector<std::int16_t>& h) {
  const std::vector<std::int16_t> e1 = tanh_all(linear(w.est1, fx::kActFrac, h, fl::kGruHidden, fl::kEstimateHidden));
  return linear(w.est2, fx::kActFrac, e1, fl::kEstimateHidden, fl::kEstimateOutputs);
}

}  // namespace refq

// Index of the first mismatch of two equally long sequences, -1 if equal.
template <class A, class B>
long first_mismatch(const A* a, const B* b, long n) {
  for (long i = 0; i < n; ++i) {
    if (a[i] != b[i]) {
      return i;
    }
  }
  return -1;
}

}  // namespace flight_test

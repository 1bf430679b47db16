// tests/flight_accuracy.hpp - the measurements behind the accuracy figures of docs/icd.md
// §8: the flight tests bound them, test_flight_icd requires the values the ICD states.
// Every measurement is deterministic (fixed grids, seeded inputs).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "flight_reference.hpp"
#include "pinpoint/flight/activations.hpp"
#include "pinpoint/flight/activations_q15.hpp"
#include "pinpoint/flight/arith.hpp"
#include "pinpoint/flight/policy.hpp"

namespace flight_test {

// Calls f(x) for every binary32 x in [lo, hi] (0 < lo <= hi), in increasing order.
template <class F>
void for_each_float(float lo, float hi, F&& f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &lo, sizeof u);
  for (;; ++u) {
    float x = 0.0f;
    std::memcpy(&x, &u, sizeof x);
    if (!(x <= hi)) break;
    f(x);
  }
}

// max |tanh_f32(x) - tanh(x)| over every binary32 x in [0.5, 20] (the largest errors lie
// there; tanh_f32 is odd bit for bit, so the negative half is the same).
inline double tanh_f32_max_error() {
  double max_err = 0.0;
  for_each_float(0.5f, 20.0f, [&max_err](float x) {
    max_err = std::fmax(max_err, std::fabs(double{fl::tanh_f32(x)} - std::tanh(double{x})));
  });
  return max_err;
}

// max |sigmoid_f32(x) - 1 / (1 + e^-x)| over every binary32 x with 1 <= |x| <= 20.
inline double sigmoid_f32_max_error() {
  double max_err = 0.0;
  for_each_float(1.0f, 20.0f, [&max_err](float x) {
    for (const float v : {x, -x}) {
      const double exact = 1.0 / (1.0 + std::exp(-double{v}));
      max_err = std::fmax(max_err, std::fabs(double{fl::sigmoid_f32(v)} - exact));
    }
  });
  return max_err;
}

// Max errors of tanh_q15 / sigmoid_q15 against tanh_f32 / sigmoid_f32 (scaled to Q0.15,
// capped at 32767), in LSB, over every Q15.16 pre-activation in [-12, 12].
struct Q15ActivationErrors {
  int tanh_lsb = 0;
  int sigmoid_lsb = 0;
  bool odd = true;  // tanh_q15(-x) == -tanh_q15(x) everywhere
};
inline Q15ActivationErrors q15_activation_errors() {
  Q15ActivationErrors e;
  for (std::int64_t pre = -(12 << 16); pre <= (12 << 16); ++pre) {
    const auto p = static_cast<std::int32_t>(pre);
    const float x = static_cast<float>(pre) / 65536.0f;
    const double t = std::fmin(double{fl::tanh_f32(x)} * 32768.0, 32767.0);
    const double s = std::fmin(double{fl::sigmoid_f32(x)} * 32768.0, 32767.0);
    const int et = static_cast<int>(std::lround(std::fabs(fx::tanh_q15(p) - t)));
    const int es = static_cast<int>(std::lround(std::fabs(fx::sigmoid_q15(p) - s)));
    e.tanh_lsb = et > e.tanh_lsb ? et : e.tanh_lsb;
    e.sigmoid_lsb = es > e.sigmoid_lsb ? es : e.sigmoid_lsb;
    e.odd = e.odd && fx::tanh_q15(-p) == -fx::tanh_q15(p);
  }
  return e;
}

template <class A>
struct Net {
  fl::PolicyState<A> state;
  fl::PolicyScratch<A> scratch;
  Net() {
    fl::policy_reset(state);
    fl::policy_clear_scratch(scratch);
  }
};

struct Obs {
  float pixels[fl::kImagePixels];
  float alt;
  float vz;
  fl::PolicyContext ctx;
};

// A context as the executive gives it: a command within Tmax, a sun above the horizon.
inline void random_context(Rng& rng, fl::PolicyContext& c) {
  for (float& v : c.prev_command) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  const double el = rng.uniform(0.05, 1.2), az = rng.uniform(0.0, 6.283185307179586);
  c.sun_dir[0] = static_cast<float>(std::cos(el) * std::cos(az));
  c.sun_dir[1] = static_cast<float>(std::cos(el) * std::sin(az));
  c.sun_dir[2] = static_cast<float>(std::sin(el));
  c.accel_residual = static_cast<float>(rng.uniform(-1.0, 1.0));
}

inline void random_obs(Rng& rng, Obs& o) {
  random_image(rng, o.pixels);
  o.alt = static_cast<float>(rng.uniform(0.0, 4000.0));
  o.vz = static_cast<float>(rng.uniform(-80.0, 20.0));
  random_context(rng, o.ctx);
}

// The float policy against the double reference over 200 random steps of each of the
// random weight sets 1, 2 and 3 (gain 2.5 for set 3): max |a - a_ref| / max(|a_ref|, 1)
// (of the action's full scale +-1; relative above it) and max |h - h_ref|.
struct FloatPolicyErrors {
  double action = 0.0;
  double hidden = 0.0;
};
inline FloatPolicyErrors float_policy_errors() {
  FloatPolicyErrors e;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto w = random_blob(seed, seed == 3u ? 2.5 : 1.0);
    auto net = std::make_unique<Net<fl::ArithF32>>();
    std::vector<double> h(fl::kGruHidden, 0.0);
    Rng rng(seed * 17);
    Obs o;
    for (int step = 0; step < 200; ++step) {
      random_obs(rng, o);
      float a[3];
      fl::policy_step<fl::ArithF32>(*w, o.pixels, o.alt, o.vz, o.ctx, net->state, net->scratch, a);
      const std::array<double, 3> r = ref::policy(*w, o.pixels, o.alt, o.vz, o.ctx, h);
      for (std::size_t i = 0; i < 3; ++i) {
        e.action = std::fmax(e.action, std::fabs(a[i] - r[i]) / std::fmax(std::fabs(r[i]), 1.0));
      }
      for (int i = 0; i < fl::kGruHidden; ++i) {
        e.hidden = std::fmax(e.hidden, std::fabs(net->state.h[i] - h[static_cast<std::size_t>(i)]));
      }
    }
  }
  return e;
}

// The fixed path against the float path on the same weights over 10 000 random steps
// (20 episodes of 500 steps, state carried; inputs seeded by `seed`): max and mean of
// |clamp(a_fixed) - clamp(a_float)| (of the full scale: the clamp range +-1), and the
// unclamped max.
struct FixedPolicyErrors {
  double max = 0.0;
  double max_unclamped = 0.0;
  double mean = 0.0;
};
inline FixedPolicyErrors fixed_policy_errors(const fl::WeightBlobF32& fw, const fl::WeightBlobQ15& qw,
                                             std::uint64_t seed) {
  const auto clamp1 = [](double v) { return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v); };
  auto nf = std::make_unique<Net<fl::ArithF32>>();
  auto nq = std::make_unique<Net<fl::ArithQ15>>();
  Rng rng(seed);
  Obs o;
  FixedPolicyErrors e;
  int n = 0;
  for (int episode = 0; episode < 20; ++episode) {
    fl::policy_reset(nf->state);
    fl::policy_reset(nq->state);
    for (int step = 0; step < 500; ++step) {
      random_obs(rng, o);
      float af[3];
      float aq[3];
      fl::policy_step<fl::ArithF32>(fw, o.pixels, o.alt, o.vz, o.ctx, nf->state, nf->scratch, af);
      fl::policy_step<fl::ArithQ15>(qw, o.pixels, o.alt, o.vz, o.ctx, nq->state, nq->scratch, aq);
      for (int i = 0; i < 3; ++i) {
        const double d = std::fabs(clamp1(aq[i]) - clamp1(af[i]));
        e.max = std::fmax(e.max, d);
        e.max_unclamped = std::fmax(e.max_unclamped, std::fabs(double{aq[i]} - af[i]));
        e.mean += d;
        ++n;
      }
    }
  }
  e.mean /= n;
  return e;
}

}  // namespace flight_test

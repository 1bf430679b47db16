// pinpoint/flight/policy.hpp - the CNN-GRU policy (spec section 5) as one template over
// the arithmetic: preprocessing, the image branch, the vector branch, the GRU and the
// head, from a camera frame and an altimeter sample to the network action a (3 floats).
//
// Preprocessing (u = (raw - offset) * scale, offsets/scales from the blob):
//   frame   p' = p, or with frame_norm = standardise (p - mean) / sqrt(var + eps) over
//           the frame (float, fixed order: the same bits on every target)
//   pixel u = (p' - image_offset) * image_scale  (fixed: then Q4.11)
//   altitude u = (alt_m - altitude_offset) * altitude_scale; vz likewise (Q4.11)
//   context  the previous command / Tmax (3), the sun direction (3) and the vertical
//            acceleration residual (1), as they are (context.hpp)
//   terminal u = tanh_f32((alt_m - terminal_offset) * terminal_scale): fine near the
//            target's height, bounded above it (scale 0: always 0)
// Image branch conv1..conv4 (tanh), flattened c * 16 + y * 4 + x -> x[0..127];
// vector branch vec: 10 -> 16, tanh -> x[128..143]; GRU 144 -> 73; fc1 30 tanh, fc2 30
// tanh, fc3 3 linear. State (h) and scratch are caller-owned; sizes are compile-time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "pinpoint/flight/activations.hpp"
#include "pinpoint/flight/arith.hpp"
#include "pinpoint/flight/context.hpp"
#include "pinpoint/flight/kernels.hpp"
#include "pinpoint/flight/shapes.hpp"

namespace pinpoint::flight {

template <class A>
struct PolicyState {
  typename A::act_t h[kGruHidden];  // GRU hidden state: persists across steps
};

template <class A>
struct PolicyScratch {
  using act_t = typename A::act_t;
  act_t image[Conv1::kPaddedInSize];  // padded, zero border
  act_t c1[Conv1::kPaddedOutSize];    // padded, zero border
  act_t c2[Conv2::kPaddedOutSize];
  act_t c3[Conv3::kPaddedOutSize];
  act_t gru_in[kGruInputs];  // [conv4 flat; vector features]
  act_t f1[kFc1];
  act_t f2[kFc2];
  typename A::pre_t gates[gru_scratch_size<Gru>()];
  typename A::pre_t out[kActions];
  act_t e1[kEstimateHidden];
  typename A::pre_t est[kEstimateOutputs];
  typename A::act_t vec_in[kVectorInputs];
  typename A::acc_t acc[conv3x3_scratch_size<Conv1>()];
};
static_assert(conv3x3_scratch_size<Conv1>() >= conv3x3_scratch_size<Conv2>() &&
                  conv3x3_scratch_size<Conv1>() >= conv3x3_scratch_size<Conv3>() &&
                  conv3x3_scratch_size<Conv1>() >= conv3x3_scratch_size<Conv4>(),
              "conv1 has the largest output plane");

template <class A>
void policy_reset(PolicyState<A>& s) {
  for (int i = 0; i < kGruHidden; ++i) {
    s.h[i] = typename A::act_t{0};
  }
}

// Every element of a fixed array to T{0}.
template <class T, class Array>
void fill_zero(Array& a) {
  for (auto& v : a) {
    v = T{0};
  }
}

// Zeroes the whole scratch (the padded borders stay zero forever after: no kernel
// writes them). Called by init().
template <class A>
void policy_clear_scratch(PolicyScratch<A>& s) {
  using act_t = typename A::act_t;
  using pre_t = typename A::pre_t;
  using acc_t = typename A::acc_t;
  fill_zero<act_t>(s.image);
  fill_zero<act_t>(s.c1);
  fill_zero<act_t>(s.c2);
  fill_zero<act_t>(s.c3);
  fill_zero<act_t>(s.gru_in);
  fill_zero<act_t>(s.f1);
  fill_zero<act_t>(s.f2);
  fill_zero<act_t>(s.vec_in);
  fill_zero<act_t>(s.e1);
  fill_zero<pre_t>(s.est);
  fill_zero<pre_t>(s.gates);
  fill_zero<pre_t>(s.out);
  fill_zero<acc_t>(s.acc);
}

// 1 / sqrt(x) for x in [2^-60, 2^60]: the classic bit-level first guess, then Newton
// steps y (3 - x y^2) / 2 in float; only IEEE multiplies and adds (with
// -ffp-contract=off), so every target gives the same bits. Relative error < 1e-6.
inline float rsqrt_newton(float x) {
  std::uint32_t i = 0;
  static_assert(sizeof(i) == sizeof(x), "float32");
  std::memcpy(&i, &x, sizeof(i));
  i = 0x5f3759dfu - (i >> 1);
  float y = 0.0f;
  std::memcpy(&y, &i, sizeof(y));
  for (int k = 0; k < 4; ++k) {
    y = y * (1.5f - 0.5f * x * y * y);
  }
  return y;
}

// A frame's standardisation p' = (p - mean) * gain: mean and 1 / sqrt(var + eps) of the
// kImagePixels values, summed in index order. eps = 2^-16 bounds the gain of a blank
// frame (the executive faults those) at 256. Why: a camera's gain and the sun's
// brightness change every pixel by one factor and offset that no flight camera knows to
// 10 %; the standardised frame does not change with them.
struct FrameStats {
  float mean;
  float gain;
};
inline FrameStats frame_stats(const float* pixels) {
  float sum = 0.0f;
  for (int i = 0; i < kImagePixels; ++i) {
    sum += pixels[i];
  }
  const float mean = sum * (1.0f / static_cast<float>(kImagePixels));
  float ss = 0.0f;
  for (int i = 0; i < kImagePixels; ++i) {
    const float d = pixels[i] - mean;
    ss += d * d;
  }
  const float var = ss * (1.0f / static_cast<float>(kImagePixels));
  return FrameStats{mean, rsqrt_newton(var + 1.0f / 65536.0f)};
}

// The frame's statistics as frame_norm asks for them (identity without standardisation),
// and pixel i as the offsets and scales see it: the one definition of the frame norm.
inline bool standardises(const Normalisation& n) {
  return n.frame_norm == static_cast<std::uint32_t>(FrameNorm::kStandardise);
}
inline FrameStats frame_norm_stats(const Normalisation& n, const float* pixels) {
  return standardises(n) ? frame_stats(pixels) : FrameStats{0.0f, 1.0f};
}
inline float normed_pixel(const Normalisation& n, const FrameStats& st, const float* pixels,
                          int i) {
  return standardises(n) ? (pixels[i] - st.mean) * st.gain : pixels[i];
}

// The frame as the offsets and scales see it (frame_norm applied), into kImagePixels floats.
inline void normalise_frame(const Normalisation& n, const float* pixels, float* out) {
  const FrameStats st = frame_norm_stats(n, pixels);
  for (int i = 0; i < kImagePixels; ++i) {
    out[i] = normed_pixel(n, st, pixels, i);
  }
}

// The context (context.hpp). Networks trained without some of its inputs carry zero
// weights in their columns (the export pads them), which leaves their sums, and so their
// outputs, bit for bit unchanged.

// The input normalisation u = (raw - offset) * scale, in float, of the blob's
// Normalisation: the one definition, called by policy_step and by the trainer, so both
// sides give the network the same bits. pixel_out(i, u) receives pixel i (row-major) in
// order; vec_u gets the altitude's and the vertical velocity's, then the context, then
// the terminal altitude.
template <class PixelOut>
void normalise_inputs(const Normalisation& n, const float* pixels, float altitude_m, float vz_mps,
                      const PolicyContext& ctx, PixelOut&& pixel_out, float vec_u[kVectorInputs]) {
  const FrameStats st = frame_norm_stats(n, pixels);
  for (int i = 0; i < kImagePixels; ++i) {
    pixel_out(i, (normed_pixel(n, st, pixels, i) - n.image_offset) * n.image_scale);
  }
  vec_u[0] = (altitude_m - n.altitude_offset) * n.altitude_scale;
  vec_u[1] = (vz_mps - n.vz_offset) * n.vz_scale;
  for (int i = 0; i < 3; ++i) {
    vec_u[kAltimeterInputs + i] = ctx.prev_command[i];
    vec_u[kAltimeterInputs + 3 + i] = ctx.sun_dir[i];
  }
  vec_u[kAltimeterInputs + 6] = ctx.accel_residual;
  vec_u[kTerminalInput] = tanh_f32((altitude_m - n.terminal_offset) * n.terminal_scale);
}
// The same into kImagePixels floats.
inline void normalise_inputs(const Normalisation& n, const float* pixels, float altitude_m,
                             float vz_mps, const PolicyContext& ctx, float* image_u,
                             float vec_u[kVectorInputs]) {
  normalise_inputs(
      n, pixels, altitude_m, vz_mps, ctx, [image_u](int i, float u) { image_u[i] = u; }, vec_u);
}
static_assert(kContextInputs == 7 && kTerminalInputs == 1,
              "normalise_inputs writes 3 + 3 + 1 context values, then the terminal altitude");

// One network step. pixels: kImagePixels floats, row-major, row 0 = image top.
// The inputs must be finite (the executive checks them); action: 3 floats out.
template <class A>
void policy_step(const typename A::Blob& w, const float* pixels, float altitude_m, float vz_mps,
                 const PolicyContext& ctx, PolicyState<A>& state, PolicyScratch<A>& s,
                 float action[3]) {
  float vec_u[kVectorInputs];
  normalise_inputs(
      w.norm, pixels, altitude_m, vz_mps, ctx,
      [&s](int i, float u) {
        const int y = i / kImageSize;
        const int x = i - y * kImageSize;
        s.image[(y + 1) * Conv1::kPaddedInW + (x + 1)] = A::input(u);
      },
      vec_u);
  for (int i = 0; i < kVectorInputs; ++i) {
    s.vec_in[i] = A::input(vec_u[i]);
  }

  conv3x3_tanh<Conv1, A, true>(w.conv1, in_frac::kConv1, s.image, s.c1, s.acc);
  conv3x3_tanh<Conv2, A, true>(w.conv2, in_frac::kHidden, s.c1, s.c2, s.acc);
  conv3x3_tanh<Conv3, A, true>(w.conv3, in_frac::kHidden, s.c2, s.c3, s.acc);
  conv3x3_tanh<Conv4, A, false>(w.conv4, in_frac::kHidden, s.c3, s.gru_in, s.acc);
  fc_tanh<VecFc, A>(w.vec, in_frac::kVec, s.vec_in, s.gru_in + kImageFeatures);
  gru_step<Gru, A>(w.gru_ih, w.gru_hh, s.gru_in, state.h, s.gates);
  fc_tanh<Fc1, A>(w.fc1, in_frac::kHidden, state.h, s.f1);
  fc_tanh<Fc2, A>(w.fc2, in_frac::kHidden, s.f1, s.f2);
  fc_pre<Fc3, A>(w.fc3, in_frac::kHidden, s.f2, s.out);
  for (int i = 0; i < kActions; ++i) {
    action[i] = A::pre_to_float(s.out[i]);
  }
}

// The state read-out (weight format 5): the network's own estimate of its position and
// velocity, est2(tanh(est1 h)) of the GRU state the last policy_step left, scaled to
// r [m] and v [m/s] in the target frame. Telemetry for a monitor; it never commands, and
// the command does not depend on it (a blob without a fitted read-out, estimate = 0,
// gives zeros).
struct StateEstimate {
  float r_m[3];
  float v_mps[3];
};
template <class A>
StateEstimate policy_estimate(const typename A::Blob& w, const PolicyState<A>& state,
                              PolicyScratch<A>& s) {
  fc_tanh<Est1, A>(w.est1, in_frac::kHidden, state.h, s.e1);
  fc_pre<Est2, A>(w.est2, in_frac::kHidden, s.e1, s.est);
  StateEstimate e{};
  for (int i = 0; i < 3; ++i) {
    e.r_m[i] = A::pre_to_float(s.est[i]) * kEstimatePosScaleM;
    e.v_mps[i] = A::pre_to_float(s.est[3 + i]) * kEstimateVelScaleMps;
  }
  return e;
}
static_assert(kEstimateOutputs == 6, "policy_estimate reads r (3) then v (3)");

}  // namespace pinpoint::flight

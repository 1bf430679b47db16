// pinpoint/flight/weights.hpp - the weight blob: layout, content hash, validation and
// the float -> fixed quantiser (shared with ground/export, so that both agree bit for bit).
//
// Layout (docs/icd.md, "Weight blob"): a fixed-size aggregate, all arrays flat and
// row-major, in this declaration order (which is also the order of the content hash and
// of the generated header's initialisers):
//   format_version, arithmetic, shape, norm, estimate (1: est1/est2 hold a fitted state
//                                read-out, 0: none, zeros),
//   conv1, conv2, conv3, conv4   weight [out][in][ky][kx], bias [out]
//   vec                          weight [16][10] (in: altitude, vertical velocity, previous
//                                command / Tmax x, y, z, sun direction x, y, z, the
//                                acceleration residual, the terminal altitude), bias [16]
//   gru_ih                       W_ih [3*73][144] rows [r; z; n], b_ih [3*73]
//                                (columns 0..127 = flattened conv4 output c*16 + y*4 + x,
//                                 columns 128..143 = vector features)
//   gru_hh                       W_hh [3*73][73] rows [r; z; n], b_hh [3*73]
//   fc1 [30][73], fc2 [30][30], fc3 [3][30] (weight [out][in], bias [out])
//   est1 [32][73], est2 [6][32]  the state read-out (telemetry; policy.hpp)
//   content_hash                 FNV-1a 64 of every field above, little-endian bytes
// Float blobs carry zero exponents; fixed blobs (int16 weights, int32 biases) carry one
// power-of-two exponent per tensor: value = integer * 2^-frac.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "pinpoint/flight/fixed_point.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "pinpoint/flight/status.hpp"

namespace pinpoint::flight {

// 7: the terminal altitude input (10 vector inputs; Normalisation's terminal_offset and
// terminal_scale); 6: the context carries the vertical acceleration residual (9 vector inputs; context.hpp);
// 5: the state read-out (estimate, est1, est2); 4: the vector branch takes the context too (8 inputs: altitude, vertical velocity, the
// previous command / Tmax, the sun direction; policy.hpp); 3: Normalisation carries the
// per-frame image normalisation (frame_norm); 2: network
// inputs in Q4.11 (1: Q3.12). A blob of another version would compute something else,
// so init() refuses it.
inline constexpr std::uint32_t kWeightFormatVersion = 7;

// Per-frame image normalisation, before the offsets and scales below.
enum class FrameNorm : std::uint32_t {
  kNone = 0,         // the pixels as they come
  kStandardise = 1,  // each frame to zero mean and unit standard deviation (policy.hpp)
};

enum class Arithmetic : std::uint32_t { kF32 = 1, kQ15 = 2 };

// Network inputs: u = (raw - offset) * scale, per input, the pixels after the frame's own
// normalisation (frame_norm). The trainer freezes its running observation statistics
// into these (offset = mean, scale = 1 / std).
struct Normalisation {
  float image_offset;  // pixel units ([0, 1] raw)
  float image_scale;
  float altitude_offset;     // m
  float altitude_scale;      // 1/m
  float vz_offset;           // m/s
  float vz_scale;            // s/m
  std::uint32_t frame_norm;  // FrameNorm
  float terminal_offset;     // m: the terminal altitude u = tanh((alt - offset) * scale)
  float terminal_scale;      // 1/m; 0: the input is off (always 0)
};

struct TensorExponents {
  std::int32_t weight_frac;  // fixed: weight = w * 2^-weight_frac; float: 0
  std::int32_t bias_frac;    // fixed: bias = b * 2^-bias_frac; float: 0
};

template <class W, class B, int NW, int NB>
struct LayerParams {
  W weight[NW];
  B bias[NB];
  TensorExponents q;
  static constexpr int kWeights = NW;
  static constexpr int kBiases = NB;
};

template <class Shape, class W, class B>
using LayerOf = LayerParams<W, B, Shape::kWeights, Shape::kBiases>;

template <class W, class B, Arithmetic Ar>
struct WeightBlob {
  using weight_t = W;
  using bias_t = B;
  static constexpr Arithmetic kArithmetic = Ar;
  std::uint32_t format_version;
  std::uint32_t arithmetic;
  ShapeSignature shape;
  Normalisation norm;
  std::uint32_t estimate;  // 1: est1/est2 hold a fitted state read-out; 0: none
  LayerOf<Conv1, W, B> conv1;
  LayerOf<Conv2, W, B> conv2;
  LayerOf<Conv3, W, B> conv3;
  LayerOf<Conv4, W, B> conv4;
  LayerOf<VecFc, W, B> vec;
  LayerParams<W, B, Gru::kWeightsIh, Gru::kBiases> gru_ih;
  LayerParams<W, B, Gru::kWeightsHh, Gru::kBiases> gru_hh;
  LayerOf<Fc1, W, B> fc1;
  LayerOf<Fc2, W, B> fc2;
  LayerOf<Fc3, W, B> fc3;
  LayerOf<Est1, W, B> est1;
  LayerOf<Est2, W, B> est2;
  std::uint64_t content_hash;
};

using WeightBlobF32 = WeightBlob<float, float, Arithmetic::kF32>;
using WeightBlobQ15 = WeightBlob<std::int16_t, std::int32_t, Arithmetic::kQ15>;

// Fractional bits of each layer's input in the fixed path.
namespace in_frac {
inline constexpr int kConv1 = fx::kInputFrac;
inline constexpr int kVec = fx::kInputFrac;
inline constexpr int kHidden = fx::kActFrac;  // every other layer reads tanh outputs / h
}  // namespace in_frac

// Calls f(name, layer, input_frac) for the twelve layers, in declaration order.
template <class Blob, class F>
constexpr void for_each_layer(Blob& b, F&& f) {
  f("conv1", b.conv1, in_frac::kConv1);
  f("conv2", b.conv2, in_frac::kHidden);
  f("conv3", b.conv3, in_frac::kHidden);
  f("conv4", b.conv4, in_frac::kHidden);
  f("vec", b.vec, in_frac::kVec);
  f("gru_ih", b.gru_ih, in_frac::kHidden);
  f("gru_hh", b.gru_hh, in_frac::kHidden);
  f("fc1", b.fc1, in_frac::kHidden);
  f("fc2", b.fc2, in_frac::kHidden);
  f("fc3", b.fc3, in_frac::kHidden);
  f("est1", b.est1, in_frac::kHidden);
  f("est2", b.est2, in_frac::kHidden);
}

inline constexpr int kWeightCount = Conv1::kWeights + Conv2::kWeights + Conv3::kWeights +
                                    Conv4::kWeights + VecFc::kWeights + Gru::kWeightsIh +
                                    Gru::kWeightsHh + Fc1::kWeights + Fc2::kWeights +
                                    Fc3::kWeights + Est1::kWeights + Est2::kWeights;
inline constexpr int kBiasCount =
    Conv1::kBiases + Conv2::kBiases + Conv3::kBiases + Conv4::kBiases + VecFc::kBiases +
    2 * Gru::kBiases + Fc1::kBiases + Fc2::kBiases + Fc3::kBiases + Est1::kBiases + Est2::kBiases;

// Flash budget (spec §11.1, docs/icd.md §8): int16 weights <= 128 KiB.
inline constexpr std::size_t kFlashBudgetBytes = std::size_t{128} * 1024;
static_assert(sizeof(WeightBlobQ15) <= kFlashBudgetBytes, "fixed weight blob over budget");

// ---- content hash -----------------------------------------------------------------
// FNV-1a 64 over the little-endian bytes of every field but content_hash, in order.
class Fnv1a64 {
 public:
  void add_byte(std::uint8_t b) {
    h_ ^= b;
    h_ *= 0x100000001b3ULL;
  }
  void add_u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
      add_byte(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu));
    }
  }
  void add(std::int32_t v) { add_u32(static_cast<std::uint32_t>(v)); }
  void add(std::uint32_t v) { add_u32(v); }
  void add(std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    add_byte(static_cast<std::uint8_t>(u & 0xFFu));
    add_byte(static_cast<std::uint8_t>(u >> 8));
  }
  void add(float v) {
    std::uint32_t u = 0;
    static_assert(sizeof(u) == sizeof(v), "float32");
    std::memcpy(&u, &v, sizeof(u));
    add_u32(u);
  }
  [[nodiscard]] std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

template <class Blob>
std::uint64_t blob_hash(const Blob& b) {
  Fnv1a64 h;
  h.add(b.format_version);
  h.add(b.arithmetic);
  h.add(b.shape.image_size);
  for (int i = 0; i < 4; ++i) {
    h.add(b.shape.conv_channels[i]);
  }
  h.add(b.shape.vector_inputs);
  h.add(b.shape.vector_features);
  h.add(b.shape.gru_inputs);
  h.add(b.shape.gru_hidden);
  for (int i = 0; i < 3; ++i) {
    h.add(b.shape.fc[i]);
  }
  const float norm[6] = {b.norm.image_offset,   b.norm.image_scale, b.norm.altitude_offset,
                         b.norm.altitude_scale, b.norm.vz_offset,   b.norm.vz_scale};
  for (float v : norm) {
    h.add(v);
  }
  h.add(b.norm.frame_norm);
  h.add(b.norm.terminal_offset);
  h.add(b.norm.terminal_scale);
  h.add(b.estimate);
  for_each_layer(b, [&h](const char*, const auto& layer, int) {
    for (int i = 0; i < layer.kWeights; ++i) {
      h.add(layer.weight[i]);
    }
    for (int i = 0; i < layer.kBiases; ++i) {
      h.add(layer.bias[i]);
    }
    h.add(layer.q.weight_frac);
    h.add(layer.q.bias_frac);
  });
  return h.value();
}

// ---- validation (init) --------------------------------------------------------------

inline bool finite_f32(float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof(u));
  return (u & 0x7F800000u) != 0x7F800000u;
}

inline bool scale_ok(float s) { return finite_f32(s) && s >= 1.0e-6f && s <= 1.0e6f; }
inline bool offset_ok(float o) { return finite_f32(o) && o >= -1.0e6f && o <= 1.0e6f; }

// Bias exponent window: bias_frac in [acc_frac - 30, acc_frac] keeps the aligned bias
// below 2^61 in magnitude, so bias + products fits the int64 accumulator.
inline constexpr int kBiasAlignMaxShift = 30;

template <class Blob>
// NOLINTNEXTLINE(readability-function-cognitive-complexity): one flat list of the ICD's init checks in their order (docs/icd.md); each layer's checks in the one lambda
InitStatus validate_blob(const Blob& b) {
  if (b.format_version != kWeightFormatVersion) {
    return InitStatus::kBlobVersion;
  }
  if (b.arithmetic != static_cast<std::uint32_t>(Blob::kArithmetic)) {
    return InitStatus::kBlobArithmetic;
  }
  if (!same_shape(b.shape, kShape)) {
    return InitStatus::kBlobShape;
  }
  const Normalisation& n = b.norm;
  if (!offset_ok(n.image_offset) || !scale_ok(n.image_scale) || !offset_ok(n.altitude_offset) ||
      !scale_ok(n.altitude_scale) || !offset_ok(n.vz_offset) || !scale_ok(n.vz_scale) ||
      (n.frame_norm != static_cast<std::uint32_t>(FrameNorm::kNone) &&
       n.frame_norm != static_cast<std::uint32_t>(FrameNorm::kStandardise)) ||
      !offset_ok(n.terminal_offset) || (n.terminal_scale != 0.0f && !scale_ok(n.terminal_scale))) {
    return InitStatus::kBlobNormalisation;
  }
  if (b.estimate > 1u) {
    return InitStatus::kBlobEstimate;
  }
  InitStatus err = InitStatus::kOk;
  for_each_layer(b, [&err](const char*, const auto& layer, int input_frac) {
    if (Blob::kArithmetic == Arithmetic::kF32) {
      if (layer.q.weight_frac != 0 || layer.q.bias_frac != 0) {
        err = InitStatus::kBlobExponent;
      }
      bool finite = true;
      for (int i = 0; i < layer.kWeights; ++i) {
        finite = finite && finite_f32(static_cast<float>(layer.weight[i]));
      }
      for (int i = 0; i < layer.kBiases; ++i) {
        finite = finite && finite_f32(static_cast<float>(layer.bias[i]));
      }
      if (!finite && err == InitStatus::kOk) {
        err = InitStatus::kBlobNonFinite;
      }
    } else {
      const int wf = layer.q.weight_frac;
      const int bf = layer.q.bias_frac;
      // wf is range-checked before it is used: wf + input_frac overflows int for a corrupt
      // wf near INT_MAX (found by tests/fuzz/fuzz_weight_blob; corpus q15_exponent_overflow).
      const bool wf_ok = wf >= fx::kMinWeightFrac && wf <= fx::kMaxWeightFrac;
      const int acc_frac = wf_ok ? wf + input_frac : 0;
      if (!wf_ok || bf < fx::kMinBiasFrac || bf > acc_frac || bf < acc_frac - kBiasAlignMaxShift) {
        err = InitStatus::kBlobExponent;
      }
    }
  });
  if (err != InitStatus::kOk) {
    return err;
  }
  if (blob_hash(b) != b.content_hash) {
    return InitStatus::kBlobHash;
  }
  return InitStatus::kOk;
}

// ---- quantiser (ground side; allocation-free, not on the inference path) -----------
// Per tensor: weight_frac = the largest exponent in [0, 30] with max|w| * 2^f < 32767;
// bias_frac = the largest exponent in [acc_frac - 30, acc_frac] with max|b| * 2^f below
// 2^31 - 1, acc_frac = weight_frac + input_frac. Values: fx::quantise_i16 / quantise_i32
// (round to nearest, ties away from zero, saturating). Fills the content hash.
inline void quantise_blob(const WeightBlobF32& in, WeightBlobQ15& out) {
  out.format_version = in.format_version;
  out.arithmetic = static_cast<std::uint32_t>(Arithmetic::kQ15);
  out.shape = in.shape;
  out.norm = in.norm;
  out.estimate = in.estimate;
  auto quantise_layer = [](const auto& src, auto& dst, int input_frac) {
    double max_w = 0.0;
    for (int i = 0; i < src.kWeights; ++i) {
      const double a = src.weight[i] < 0.0f ? -double{src.weight[i]} : double{src.weight[i]};
      max_w = a > max_w ? a : max_w;
    }
    double max_b = 0.0;
    for (int i = 0; i < src.kBiases; ++i) {
      const double a = src.bias[i] < 0.0f ? -double{src.bias[i]} : double{src.bias[i]};
      max_b = a > max_b ? a : max_b;
    }
    const int wf = fx::choose_frac(max_w, 32767, fx::kMaxWeightFrac);
    const int acc_frac = wf + input_frac;
    int bf = fx::choose_frac(max_b, 2147483647LL, acc_frac);
    if (bf < acc_frac - kBiasAlignMaxShift) {
      bf = acc_frac - kBiasAlignMaxShift;
    }
    bf = bf < fx::kMinBiasFrac ? fx::kMinBiasFrac : bf;
    dst.q.weight_frac = wf;
    dst.q.bias_frac = bf;
    for (int i = 0; i < src.kWeights; ++i) {
      dst.weight[i] = fx::quantise_i16(double{src.weight[i]}, wf);
    }
    for (int i = 0; i < src.kBiases; ++i) {
      dst.bias[i] = fx::quantise_i32(double{src.bias[i]}, bf);
    }
  };
  quantise_layer(in.conv1, out.conv1, in_frac::kConv1);
  quantise_layer(in.conv2, out.conv2, in_frac::kHidden);
  quantise_layer(in.conv3, out.conv3, in_frac::kHidden);
  quantise_layer(in.conv4, out.conv4, in_frac::kHidden);
  quantise_layer(in.vec, out.vec, in_frac::kVec);
  quantise_layer(in.gru_ih, out.gru_ih, in_frac::kHidden);
  quantise_layer(in.gru_hh, out.gru_hh, in_frac::kHidden);
  quantise_layer(in.fc1, out.fc1, in_frac::kHidden);
  quantise_layer(in.fc2, out.fc2, in_frac::kHidden);
  quantise_layer(in.fc3, out.fc3, in_frac::kHidden);
  quantise_layer(in.est1, out.est1, in_frac::kHidden);
  quantise_layer(in.est2, out.est2, in_frac::kHidden);
  out.content_hash = blob_hash(out);
}

// Stamps version, arithmetic, shape and hash of a float blob filled by the trainer.
inline void finalise_blob(WeightBlobF32& b) {
  b.format_version = kWeightFormatVersion;
  b.arithmetic = static_cast<std::uint32_t>(Arithmetic::kF32);
  b.shape = kShape;
  for_each_layer(b, [](const char*, auto& layer, int) { layer.q = TensorExponents{0, 0}; });
  b.content_hash = blob_hash(b);
}

}  // namespace pinpoint::flight

// pinpoint/flight/shapes.hpp - the policy network's layer dimensions (spec section 5).
//
// Every kernel is instantiated on one of these shape types; every loop bound of the
// inference path is one of these constants. Activations are stored channel-major (CHW,
// PyTorch's layout), row 0 = image top; the input of each convolution is kept in a
// zero-bordered ("padded") plane of (H + 2) x (W + 2) per channel, so that the 3x3
// windows never test bounds. 'same' padding means PyTorch Conv2d(k=3, padding=1): one
// zero row/column on every side, also for the stride-2 layers (out = ceil(in / 2)).
#pragma once

#include <cstdint>

#ifndef PINPOINT_FLIGHT_IMAGE_SIZE
#define PINPOINT_FLIGHT_IMAGE_SIZE 16
#endif

namespace pinpoint::flight {

inline constexpr int kImageSize = PINPOINT_FLIGHT_IMAGE_SIZE;  // N x N camera pixels
static_assert(kImageSize >= 4 && kImageSize % 4 == 0 && kImageSize <= 64,
              "the two stride-2 layers need N divisible by 4");
inline constexpr int kImagePixels = kImageSize * kImageSize;

template <int InH, int InW, int InC, int OutC, int Stride>
struct Conv3x3Shape {
  static_assert(Stride == 1 || Stride == 2, "stride 1 or 2");
  static constexpr int kInH = InH;
  static constexpr int kInW = InW;
  static constexpr int kInC = InC;
  static constexpr int kOutC = OutC;
  static constexpr int kStride = Stride;
  static constexpr int kOutH = (InH + Stride - 1) / Stride;
  static constexpr int kOutW = (InW + Stride - 1) / Stride;
  static constexpr int kFanIn = InC * 9;
  static constexpr int kWeights = OutC * InC * 9;  // [out][in][ky][kx]
  static constexpr int kBiases = OutC;
  static constexpr int kPaddedInW = InW + 2;
  static constexpr int kPaddedInPlane = (InH + 2) * (InW + 2);
  static constexpr int kPaddedInSize = InC * kPaddedInPlane;
  static constexpr int kOutPlane = kOutH * kOutW;
  static constexpr int kPaddedOutW = kOutW + 2;
  static constexpr int kPaddedOutPlane = (kOutH + 2) * (kOutW + 2);
  static constexpr int kPaddedOutSize = OutC * kPaddedOutPlane;
  static constexpr int kOutSize = OutC * kOutPlane;
};

template <int In, int Out>
struct FcShape {
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  static constexpr int kFanIn = In;
  static constexpr int kWeights = Out * In;  // [out][in]
  static constexpr int kBiases = Out;
};

// PyTorch nn.GRU(In, Hidden), one layer: gates stacked [r; z; n] in the weight rows.
template <int In, int Hidden>
struct GruShape {
  static constexpr int kIn = In;
  static constexpr int kHidden = Hidden;
  static constexpr int kGates = 3 * Hidden;
  static constexpr int kWeightsIh = kGates * In;      // W_ih [3H][In]
  static constexpr int kWeightsHh = kGates * Hidden;  // W_hh [3H][H]
  static constexpr int kBiases = kGates;              // b_ih, b_hh: [3H] each
};

// The vector branch's inputs (weight format 7): altitude and vertical velocity
// (normalised), then the context: the previous step's command as a fraction of Tmax (3),
// the unit vector to the sun in the target frame (3) and the vertical acceleration
// residual (1) (context.hpp says why), then the terminal altitude: the altitude again,
// through tanh about the target's height (policy.hpp), so that the last metres are not
// a thousandth of an input that spans the whole descent.
inline constexpr int kAltimeterInputs = 2;
inline constexpr int kContextInputs = 7;
inline constexpr int kTerminalInputs = 1;
inline constexpr int kTerminalInput = kAltimeterInputs + kContextInputs;  // its index
inline constexpr int kVectorInputs = kAltimeterInputs + kContextInputs + kTerminalInputs;
inline constexpr int kVectorFeatures = 16;  // width of the vector branch (tanh)
inline constexpr int kGruHidden = 73;
inline constexpr int kFc1 = 30;
inline constexpr int kFc2 = 30;
inline constexpr int kActions = 3;

using Conv1 = Conv3x3Shape<kImageSize, kImageSize, 1, 4, 1>;
using Conv2 = Conv3x3Shape<Conv1::kOutH, Conv1::kOutW, 4, 4, 2>;
using Conv3 = Conv3x3Shape<Conv2::kOutH, Conv2::kOutW, 4, 8, 1>;
using Conv4 = Conv3x3Shape<Conv3::kOutH, Conv3::kOutW, 8, 8, 2>;
inline constexpr int kImageFeatures = Conv4::kOutSize;  // 8 x 4 x 4 = 128 (N = 16)
using VecFc = FcShape<kVectorInputs, kVectorFeatures>;
inline constexpr int kGruInputs = kImageFeatures + kVectorFeatures;  // [image; vector]
using Gru = GruShape<kGruInputs, kGruHidden>;
using Fc1 = FcShape<kGruHidden, kFc1>;
using Fc2 = FcShape<kFc1, kFc2>;
using Fc3 = FcShape<kFc2, kActions>;

// The state read-out (weight format 5; telemetry that never commands, docs/icd.md "State
// estimate"): GRU state -> est1 (tanh) -> est2 (linear) = the network's estimate of its
// position r / kEstimatePosScaleM and velocity v / kEstimateVelScaleMps (policy.hpp).
inline constexpr int kEstimateHidden = 32;
inline constexpr int kEstimateOutputs = 6;
using Est1 = FcShape<kGruHidden, kEstimateHidden>;
using Est2 = FcShape<kEstimateHidden, kEstimateOutputs>;
inline constexpr float kEstimatePosScaleM = 1000.0f;
inline constexpr float kEstimateVelScaleMps = 50.0f;

// The shape signature a weight header carries and the module compares (static_assert in
// the header, run-time check in init()).
struct ShapeSignature {
  std::int32_t image_size;
  std::int32_t conv_channels[4];
  std::int32_t vector_inputs;
  std::int32_t vector_features;
  std::int32_t gru_inputs;
  std::int32_t gru_hidden;
  std::int32_t fc[3];
};

inline constexpr ShapeSignature kShape = {kImageSize,
                                          {Conv1::kOutC, Conv2::kOutC, Conv3::kOutC, Conv4::kOutC},
                                          kVectorInputs,
                                          kVectorFeatures,
                                          kGruInputs,
                                          kGruHidden,
                                          {kFc1, kFc2, kActions}};

constexpr bool same_shape(const ShapeSignature& a, const ShapeSignature& b) {
  bool same = a.image_size == b.image_size && a.vector_inputs == b.vector_inputs &&
              a.vector_features == b.vector_features && a.gru_inputs == b.gru_inputs &&
              a.gru_hidden == b.gru_hidden;
  for (int i = 0; i < 4; ++i) {
    same = same && a.conv_channels[i] == b.conv_channels[i];
  }
  for (int i = 0; i < 3; ++i) {
    same = same && a.fc[i] == b.fc[i];
  }
  return same;
}

}  // namespace pinpoint::flight

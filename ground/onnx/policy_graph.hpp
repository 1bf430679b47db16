// ground/onnx/policy_graph.hpp - the flight network (the trainer's PolicyNet, CNN-GRU)
// as an ONNX graph of ONE step, and back (docs/python.md, "ONNX").
//
// Graph (opset 13, IR version 7, float32, batch 1):
//   inputs  frame  [1, 1, S, S]  the camera frame after the flight module's frame
//                                normalisation (standardised when frame_norm says so,
//                                the raw frame otherwise), row 0 the image top
//           vector [1, 8]        altitude [m], vertical velocity [m/s], previous command
//                                / Tmax (3), sun direction (3): flight::policy_step's
//           h      [1, 73]       the GRU state (zero at an episode start)
//   outputs action [1, 3]        fc3's linear output: the network action before the
//                                executive clamps it and scales it by Tmax
//           h_next [1, 73]       the GRU state after the step
//   u = (frame - norm.image_offset) * norm.image_scale; conv1..conv4 (Conv 3x3, pads 1,
//   strides 1, 2, 1, 2) + Tanh; Reshape [1, 128]; (vector - norm.vector_offset) *
//   norm.vector_scale (the context has offset 0, scale 1), Slice of the first 2 for a
//   network without the context; vec Gemm + Tanh; Concat [1, 144]; GRU (hidden 73,
//   linear_before_reset 1: PyTorch's cell; W, R, B in ONNX's gate order z, r, h);
//   fc1, fc2 Gemm + Tanh, fc3 Gemm.
// Initializers: norm.image_offset, norm.image_scale (1 element), norm.vector_offset,
// norm.vector_scale [8], convK.weight [out, in, 3, 3], convK.bias, vec.weight [16, 2|8],
// vec.bias, fcK.weight [out, in], fcK.bias (PyTorch's nn.Conv2d / nn.Linear layouts), and
// the GRU node's W [1, 219, 144], R [1, 219, 73], B [1, 438] under any names (ours:
// gru.W, gru.R, gru.B; PyTorch's nn.GRU export: onnx::GRU_NNN).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ground/nn/policy_net.hpp"
#include "ground/onnx/onnx_model.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::onnx {

inline constexpr std::int64_t kOpset = 13;
inline constexpr std::int64_t kIrVersion = 7;
// Metadata key of the frame normalisation the graph's frame input has had ("none" or
// "standardise", train.frame_norm's values).
inline constexpr const char* kFrameNormKey = "pinpoint.frame_norm";

// The graph of `net` (recurrent) with the input normalisation `norm`; metadata_props as
// given (the frame_norm entry is added from norm).
Model policy_model(const nn::PolicyNet<float>& net, const flight::Normalisation& norm,
                   std::vector<std::pair<std::string, std::string>> metadata);

struct PolicyWeights {
  nn::PolicyNet<float> net;  // recurrent; context() from vec.weight's width
  flight::Normalisation norm{};
  std::optional<std::string> frame_norm;  // the metadata's, if any ("none" / "standardise")
  explicit PolicyWeights(int vector_inputs) : net(nn::PolicyNet<float>::with_vector_width(true, vector_inputs)) {}
};

// The weights of a policy graph. Checks the opset, the graph's inputs and outputs, that
// every node is one of the ops of the graph above (default domain), the attributes of
// the Conv, Gemm and GRU nodes, and every initializer's presence, type, shape and
// finiteness; throws InputError naming `source`, the tensor or node, and the value.
// (The weights are taken by name; the wiring between the nodes is not traced.)
std::unique_ptr<PolicyWeights> read_policy_model(const Model& m, const std::string& source);

}  // namespace pinpoint::onnx

// ground/nn/tensor.hpp - the matrix types and parameter views of the trainer's networks.
//
// Conventions (every layer of ground/nn):
// - A batch is a matrix whose COLUMNS are samples: features x N, column-major.
// - Image activations are CHW per column: row index c * H * W + y * W + x (the flight
//   module's layout, shapes.hpp), row 0 of the image = top.
// - Sequences are time-major: column t * B + b is step t of sequence (window) b, so the
//   B columns of one step are contiguous (one GEMM per step in the GRU).
// - Every network is a template over the scalar S: float for training (the flight's
//   activation approximations), double for the finite-difference gradient checks.
// - Gradients accumulate (+=) into the layers' grad buffers; zero them with zero_grad().
// - Work buffers are members, sized on first use for a batch size and reused: after the
//   first call for a given N a forward/backward pass does not allocate.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace pinpoint::nn {

template <class S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S>
using CRef = Eigen::Ref<const Mat<S>>;
template <class S>
using MRef = Eigen::Ref<Mat<S>>;

// A named, contiguous parameter tensor and its gradient (same size, same layout).
// Views point into the layers (data and name): collect them once the network object is
// at its final address (copying or moving a network invalidates its views).
template <class S>
struct ParamView {
  const char* name;
  S* value;
  S* grad;
  Eigen::Index size;
};

template <class S>
using ParamList = std::vector<ParamView<S>>;

template <class S>
Eigen::Index param_count(const ParamList<S>& ps) {
  Eigen::Index n = 0;
  for (const auto& p : ps) {
    n += p.size;
  }
  return n;
}

template <class S>
void zero_grads(const ParamList<S>& ps) {
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      p.grad[i] = S{0};
    }
  }
}

// Flat copies, in list order (for Adam, checkpoints and gradient checks).
template <class S>
void get_values(const ParamList<S>& ps, Vec<S>& out) {
  out.resize(param_count(ps));
  Eigen::Index k = 0;
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      out[k++] = p.value[i];
    }
  }
}
template <class S>
void set_values(const ParamList<S>& ps, const Vec<S>& in) {
  Eigen::Index k = 0;
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      p.value[i] = in[k++];
    }
  }
}
template <class S>
void get_grads(const ParamList<S>& ps, Vec<S>& out) {
  out.resize(param_count(ps));
  Eigen::Index k = 0;
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      out[k++] = p.grad[i];
    }
  }
}

}  // namespace pinpoint::nn

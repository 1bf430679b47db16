// ground/nn/mlp.hpp - a stack of Dense layers: tanh hidden layers, linear output.
// The critic of spec section 5 is Mlp({5, 60, 17, 5, 1}).
#pragma once

#include <string>
#include <vector>

#include "ground/nn/dense.hpp"

namespace pinpoint::nn {

template <class S>
struct Mlp {
  std::vector<Dense<S>> layers;
  std::vector<Mat<S>> acts_;   // acts_[i]: output of layer i
  std::vector<Mat<S>> grads_;  // grads_[i]: dL/d output of layer i
  Mat<S> dx_;

  Mlp() = default;
  // dims: {in, hidden..., out}
  Mlp(const std::vector<int>& dims, const std::string& name) {
    for (std::size_t i = 0; i + 1 < dims.size(); ++i) {
      const bool last = i + 2 == dims.size();
      layers.emplace_back(dims[i], dims[i + 1], last ? Activation::kLinear : Activation::kTanh,
                          name + ".fc" + std::to_string(i + 1));
    }
    acts_.resize(layers.size());
    grads_.resize(layers.size());
  }

  int in() const { return layers.front().in(); }
  int out() const { return layers.back().out(); }

  void collect(ParamList<S>& ps) {
    for (auto& l : layers) {
      l.collect(ps);
    }
  }

  // x: in x N. Returns the output (out x N), valid until the next forward.
  const Mat<S>& forward(const CRef<S>& x) {
    for (std::size_t i = 0; i < layers.size(); ++i) {
      acts_[i].resize(layers[i].out(), x.cols());
      layers[i].forward(i == 0 ? x : CRef<S>(acts_[i - 1]), acts_[i]);
    }
    return acts_.back();
  }

  // dy: out x N, gradient w.r.t. the output of the last forward(x).
  void backward(const CRef<S>& x, const CRef<S>& dy, Mat<S>* dx) {
    const std::size_t L = layers.size();
    for (std::size_t k = L; k-- > 0;) {
      const CRef<S> in = k == 0 ? x : CRef<S>(acts_[k - 1]);
      const CRef<S> g = k + 1 == L ? dy : CRef<S>(grads_[k]);
      Mat<S>* dst = k == 0 ? dx : &grads_[k - 1];
      layers[k].backward(in, acts_[k], g, dst);
    }
  }
};

}  // namespace pinpoint::nn

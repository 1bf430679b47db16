// ground/nn/dense.hpp - fully connected layer y = act(W x + b), batched (columns).
//
// W is [out][in] in the flight blob's order (W(o, i) = blob.weight[o * in + i]).
// Activation: tanh (Act<S>) or linear.
#pragma once

#include <string>

#include "ground/nn/activation.hpp"
#include "ground/nn/gemm.hpp"
#include "ground/nn/tensor.hpp"

namespace pinpoint::nn {

enum class Activation { kTanh, kLinear };

template <class S>
struct Dense {
  Mat<S> W, dW;
  Vec<S> b, db;
  Activation act = Activation::kTanh;
  std::string name;
  std::string w_name, b_name;
  Mat<S> dpre_;  // work buffer (out x N)

  Dense() = default;
  Dense(int in, int out, Activation a, std::string layer_name)
      : W(Mat<S>::Zero(out, in)),
        dW(Mat<S>::Zero(out, in)),
        b(Vec<S>::Zero(out)),
        db(Vec<S>::Zero(out)),
        act(a),
        name(std::move(layer_name)),
        w_name(name + ".weight"),
        b_name(name + ".bias") {}

  int in() const { return static_cast<int>(W.cols()); }
  int out() const { return static_cast<int>(W.rows()); }

  void collect(ParamList<S>& ps) {
    ps.push_back({w_name.c_str(), W.data(), dW.data(), W.size()});
    ps.push_back({b_name.c_str(), b.data(), db.data(), b.size()});
  }

  // x: in x N, y: out x N (written).
  void forward(const CRef<S>& x, MRef<S> y) const {
    gemm(W, x, y, false);
    for (Eigen::Index j = 0; j < y.cols(); ++j) {
      S* yj = y.data() + j * y.outerStride();
      for (Eigen::Index i = 0; i < y.rows(); ++i) {
        yj[i] += b[i];
      }
      if (act == Activation::kTanh) {
        Act<S>::tanh_n(yj, y.rows());
      }
    }
  }

  // Accumulates dW, db; dx (in x N) is written if non-null.
  void backward(const CRef<S>& x, const CRef<S>& y, const CRef<S>& dy, Mat<S>* dx) {
    dpre_.resize(y.rows(), y.cols());
    if (act == Activation::kTanh) {
      dpre_.array() = dy.array() * (S{1} - y.array().square());
    } else {
      dpre_ = dy;
    }
    gemm(dpre_, x.transpose(), dW, true);
    db.noalias() += dpre_.rowwise().sum();
    if (dx != nullptr) {
      dx->resize(W.cols(), x.cols());
      gemm(W.transpose(), dpre_, *dx, false);
    }
  }
};

}  // namespace pinpoint::nn

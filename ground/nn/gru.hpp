// ground/nn/gru.hpp - GRU cell with PyTorch's equations, unrolled over T steps of B
// sequences, with backpropagation through time.
//
//   gi = W_ih x + b_ih, gh = W_hh hp + b_hh (rows [r; z; n], H each)
//   r = sigmoid(gi_r + gh_r), z = sigmoid(gi_z + gh_z), n = tanh(gi_n + r * gh_n)
//   h = n + z * (hp - n)          (= (1 - z) n + z hp, the flight module's evaluation)
// hp of step t is keep(t, b) * h(t - 1) (h(-1) = h0): keep = 0 resets the hidden state
// at an episode start inside a window (done mask), keep = 1 carries it.
// Time-major columns: column t * B + b (see tensor.hpp).
#pragma once

#include <string>

#include "ground/nn/activation.hpp"
#include "ground/nn/gemm.hpp"
#include "ground/nn/tensor.hpp"

namespace pinpoint::nn {

template <class S>
struct Gru {
  int in = 0, hidden = 0;
  Mat<S> W_ih, dW_ih;  // 3H x In
  Mat<S> W_hh, dW_hh;  // 3H x H
  Vec<S> b_ih, db_ih, b_hh, db_hh;
  std::string name, n_wih, n_whh, n_bih, n_bhh;

  // Forward record (T*B columns) and work buffers.
  Mat<S> gi_;         // 3H x TB: W_ih x + b_ih
  Mat<S> gh_;         // 3H x TB: W_hh hp + b_hh
  Mat<S> r_, z_, n_;  // H x TB
  Mat<S> hp_;         // H x TB: the (masked) previous state each step used
  Mat<S> dgi_, dgh_;  // 3H x TB
  Mat<S> dh_, dhp_;   // H x B
  Mat<S> keep_;       // T x B
  int T_ = 0, B_ = 0;

  Gru() = default;
  Gru(int In, int H, std::string layer_name)
      : in(In),
        hidden(H),
        W_ih(Mat<S>::Zero(3 * H, In)),
        dW_ih(Mat<S>::Zero(3 * H, In)),
        W_hh(Mat<S>::Zero(3 * H, H)),
        dW_hh(Mat<S>::Zero(3 * H, H)),
        b_ih(Vec<S>::Zero(3 * H)),
        db_ih(Vec<S>::Zero(3 * H)),
        b_hh(Vec<S>::Zero(3 * H)),
        db_hh(Vec<S>::Zero(3 * H)),
        name(std::move(layer_name)),
        n_wih(name + ".weight_ih"),
        n_whh(name + ".weight_hh"),
        n_bih(name + ".bias_ih"),
        n_bhh(name + ".bias_hh") {}

  void collect(ParamList<S>& ps) {
    ps.push_back({n_wih.c_str(), W_ih.data(), dW_ih.data(), W_ih.size()});
    ps.push_back({n_whh.c_str(), W_hh.data(), dW_hh.data(), W_hh.size()});
    ps.push_back({n_bih.c_str(), b_ih.data(), db_ih.data(), b_ih.size()});
    ps.push_back({n_bhh.c_str(), b_hh.data(), db_hh.data(), b_hh.size()});
  }

  // x: In x TB, h0: H x B, keep: T x B (1 carry, 0 reset), hout: H x TB (written).
  void forward(const CRef<S>& x, const CRef<S>& h0, const CRef<S>& keep, int T, int B, MRef<S> hout) {
    T_ = T;
    B_ = B;
    const int H = hidden;
    const Eigen::Index TB = static_cast<Eigen::Index>(T) * B;
    gi_.resize(3 * H, TB);
    gemm(W_ih, x, gi_, false);
    gi_.colwise() += b_ih;
    gh_.resize(3 * H, TB);
    r_.resize(H, TB);
    z_.resize(H, TB);
    n_.resize(H, TB);
    hp_.resize(H, TB);
    keep_ = keep;
    for (int t = 0; t < T; ++t) {
      const Eigen::Index c0 = static_cast<Eigen::Index>(t) * B;
      for (int b = 0; b < B; ++b) {
        const S k = keep(t, b);
        if (t == 0) {
          hp_.col(c0 + b) = k * h0.col(b);
        } else {
          hp_.col(c0 + b) = k * hout.col(c0 - B + b);
        }
      }
      gemm(W_hh, hp_.middleCols(c0, B), gh_.middleCols(c0, B), false);
      gh_.middleCols(c0, B).colwise() += b_hh;
      // Gates over the H x B block of this step (contiguous columns).
      auto gir = gi_.block(0, c0, H, B);
      auto giz = gi_.block(H, c0, H, B);
      auto gin = gi_.block(2 * H, c0, H, B);
      auto ghr = gh_.block(0, c0, H, B);
      auto ghz = gh_.block(H, c0, H, B);
      auto ghn = gh_.block(2 * H, c0, H, B);
      auto r = r_.middleCols(c0, B);
      auto z = z_.middleCols(c0, B);
      auto n = n_.middleCols(c0, B);
      r = gir + ghr;
      Act<S>::sigmoid_n(r.data(), static_cast<long>(H) * B);
      z = giz + ghz;
      Act<S>::sigmoid_n(z.data(), static_cast<long>(H) * B);
      n.array() = gin.array() + r.array() * ghn.array();
      Act<S>::tanh_n(n.data(), static_cast<long>(H) * B);
      hout.middleCols(c0, B).array() = n.array() + z.array() * (hp_.middleCols(c0, B).array() - n.array());
    }
  }

  // dhout: H x TB, the loss gradient w.r.t. every output h (t, b) from the layers above
  // (the recurrent path is added here). Accumulates all parameter gradients; writes
  // dx (In x TB) and dh0 (H x B) if non-null.
  void backward(const CRef<S>& x, const CRef<S>& dhout, Mat<S>* dx, Mat<S>* dh0) {
    const int H = hidden;
    const int T = T_;
    const int B = B_;
    const Eigen::Index TB = static_cast<Eigen::Index>(T) * B;
    dgi_.resize(3 * H, TB);
    dgh_.resize(3 * H, TB);
    dh_.resize(H, B);
    dhp_.resize(H, B);
    dhp_.setZero();  // the carry from step t + 1 (already masked)
    for (int t = T - 1; t >= 0; --t) {
      const Eigen::Index c0 = static_cast<Eigen::Index>(t) * B;
      dh_ = dhout.middleCols(c0, B) + dhp_;
      // Element-wise over the H x B block of this step (array expressions: vectorised,
      // the same operations per element as written).
      const auto g = dh_.array();
      const auto r = r_.middleCols(c0, B).array();
      const auto z = z_.middleCols(c0, B).array();
      const auto n = n_.middleCols(c0, B).array();
      const auto hp = hp_.middleCols(c0, B).array();
      auto dar = dgi_.block(0, c0, H, B).array();
      auto daz = dgi_.block(H, c0, H, B).array();
      auto dan = dgi_.block(2 * H, c0, H, B).array();
      dan = (g * (S{1} - z)) * (S{1} - n * n);
      dar = dan * gh_.block(2 * H, c0, H, B).array() * r * (S{1} - r);
      daz = (g * (hp - n)) * z * (S{1} - z);
      dgh_.block(0, c0, H, B) = dgi_.block(0, c0, H, B);
      dgh_.block(H, c0, H, B) = dgi_.block(H, c0, H, B);
      dgh_.block(2 * H, c0, H, B).array() = dan * r;
      dhp_.array() = g * z;  // direct path hp -> h
      gemm(W_hh.transpose(), dgh_.middleCols(c0, B), dhp_, true);
      for (int b = 0; b < B; ++b) {
        dhp_.col(b) *= keep_(t, b);
      }
    }
    if (dh0 != nullptr) {
      *dh0 = dhp_;
    }
    gemm(dgi_, x.transpose(), dW_ih, true);
    db_ih.noalias() += dgi_.rowwise().sum();
    gemm(dgh_, hp_.transpose(), dW_hh, true);
    db_hh.noalias() += dgh_.rowwise().sum();
    if (dx != nullptr) {
      dx->resize(in, TB);
      gemm(W_ih.transpose(), dgi_, *dx, false);
    }
  }
};

}  // namespace pinpoint::nn

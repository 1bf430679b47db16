// ground/nn/init.hpp - orthogonal initialisation (Saxe et al.; the PPO codebases'
// default) from the project's own generator (common/rng.hpp: same bits on every platform).
//
// init_orthogonal(W, gain): W (rows x cols) = gain * the orthogonal factor Q of a QR
// decomposition of a standard-normal matrix (rows >= cols: orthonormal columns; else
// orthonormal rows), signs fixed by diag(R) so that Q is uniformly (Haar) distributed.
// Conv weights are treated as out x (in * 9); the GRU's W_ih and W_hh per gate block.
// Biases are zero.
#pragma once

#include <Eigen/QR>

#include "ground/nn/mlp.hpp"
#include "ground/nn/policy_net.hpp"
#include "common/rng.hpp"

namespace pinpoint::nn {

template <class Derived>
void init_orthogonal(Eigen::MatrixBase<Derived>& W, double gain, Rng& rng) {
  using S = typename Derived::Scalar;
  const Eigen::Index rows = W.rows();
  const Eigen::Index cols = W.cols();
  const bool tall = rows >= cols;
  const Eigen::Index m = tall ? rows : cols;
  const Eigen::Index n = tall ? cols : rows;
  Eigen::MatrixXd A(m, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      A(i, j) = rng.normal();
    }
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, n);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(n).template triangularView<Eigen::Upper>();
  for (Eigen::Index j = 0; j < n; ++j) {
    if (R(j, j) < 0.0) {
      Q.col(j) = -Q.col(j);
    }
  }
  if (tall) {
    W = (gain * Q).template cast<S>();
  } else {
    W = (gain * Q.transpose()).template cast<S>();
  }
}

struct InitGains {
  double hidden = 1.4142135623730951;  // sqrt(2): conv, vec, fc1, fc2, critic hidden
  double gru = 1.0;                    // every GRU gate block
  double policy_out = 0.01;            // fc3: near-zero initial action mean
  double critic_out = 1.0;
};

template <class S>
void init_policy(PolicyNet<S>& p, Rng& rng, const InitGains& g = {}) {
  auto dense = [&](Dense<S>& d, double gain) {
    init_orthogonal(d.W, gain, rng);
    d.b.setZero();
  };
  auto conv = [&](Conv3x3<S>& c) {
    init_orthogonal(c.W, g.hidden, rng);
    c.b.setZero();
  };
  conv(p.conv1);
  conv(p.conv2);
  conv(p.conv3);
  conv(p.conv4);
  dense(p.vec, g.hidden);
  const int H = p.gru.hidden;
  for (int gate = 0; gate < 3; ++gate) {
    auto ih = p.gru.W_ih.middleRows(gate * H, H);
    auto hh = p.gru.W_hh.middleRows(gate * H, H);
    init_orthogonal(ih, g.gru, rng);
    init_orthogonal(hh, g.gru, rng);
  }
  p.gru.b_ih.setZero();
  p.gru.b_hh.setZero();
  dense(p.fc1, g.hidden);
  dense(p.fc2, g.hidden);
  dense(p.fc3, g.policy_out);
  // Drawn last, so that the GRU network initialises as it always has.
  if (!p.recurrent) dense(p.ff, g.hidden);
}

template <class S>
void init_mlp(Mlp<S>& m, Rng& rng, double hidden_gain, double out_gain) {
  for (std::size_t i = 0; i < m.layers.size(); ++i) {
    init_orthogonal(m.layers[i].W, i + 1 == m.layers.size() ? out_gain : hidden_gain, rng);
    m.layers[i].b.setZero();
  }
}

}  // namespace pinpoint::nn

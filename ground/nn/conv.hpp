// ground/nn/conv.hpp - 3x3 convolution + tanh, 'same' padding (PyTorch padding=1),
// stride 1 or 2, batched by im2col + one GEMM (the long P * N dimension as GEMM's m).
//
// Shapes follow flight/shapes.hpp: out = ceil(in / stride); input pixel of output
// (oy, ox), tap (ky, kx): (oy * stride + ky - 1, ox * stride + kx - 1), zero outside.
// Weights W(co, (ci * 3 + ky) * 3 + kx) = blob.weight[((co * inC + ci) * 3 + ky) * 3 + kx]
// (row-major [out][in][ky][kx] of the flight blob). x: inC*H*W x N, y: outC*OH*OW x N (CHW).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "ground/nn/activation.hpp"
#include "ground/nn/gemm.hpp"
#include "ground/nn/tensor.hpp"

namespace pinpoint::nn {

template <class S>
struct Conv3x3 {
  int in_c = 0, in_h = 0, in_w = 0, out_c = 0, stride = 1, out_h = 0, out_w = 0;
  Mat<S> W, dW;  // out_c x in_c*9
  Vec<S> b, db;
  std::string name, w_name, b_name;
  // Per kx: the output columns [ox0, ox1) whose input column ox * stride + kx - 1 lies
  // inside the image, and the input column ix0 of ox0 (rows are handled per oy).
  struct Run {
    int ox0, ox1, ix0;
  };
  std::vector<Run> runs_;
  static constexpr Eigen::Index kSampleBlock = 16;
  Mat<S> col_;            // (P * N) x K: im2col, transposed (row n * P + p)
  Mat<S> pre_;            // (P * N) x out_c: W x + (no bias), then dpre in backward
  Mat<S> dcol_;           // (P * N) x K

  Conv3x3() = default;
  Conv3x3(int inC, int H, int Wd, int outC, int s, std::string layer_name)
      : in_c(inC), in_h(H), in_w(Wd), out_c(outC), stride(s),
        out_h((H + s - 1) / s), out_w((Wd + s - 1) / s),
        W(Mat<S>::Zero(outC, inC * 9)), dW(Mat<S>::Zero(outC, inC * 9)),
        b(Vec<S>::Zero(outC)), db(Vec<S>::Zero(outC)),
        name(std::move(layer_name)), w_name(name + ".weight"), b_name(name + ".bias") {
    for (int kx = 0; kx < 3; ++kx) {
      int ox0 = 0;
      while (ox0 < out_w && ox0 * stride + kx - 1 < 0) ++ox0;
      int ox1 = ox0;
      while (ox1 < out_w && ox1 * stride + kx - 1 < in_w) ++ox1;
      runs_.push_back(Run{ox0, ox1, ox0 * stride + kx - 1});
    }
  }

  int in_size() const { return in_c * in_h * in_w; }
  int out_plane() const { return out_h * out_w; }
  int out_size() const { return out_c * out_h * out_w; }
  int fan_in() const { return in_c * 9; }

  void collect(ParamList<S>& ps) {
    ps.push_back({w_name.c_str(), W.data(), dW.data(), W.size()});
    ps.push_back({b_name.c_str(), b.data(), db.data(), b.size()});
  }

  // x: in_size x N, y: out_size x N (written).
  // im2col transposed: colT (P*N x K), row n * P + p = the K taps of output pixel p of
  // sample n; preT = colT * W^T (P*N x outC): the long dimension is GEMM's m.
  void forward(const CRef<S>& x, MRef<S> y) {
    const Eigen::Index N = x.cols();
    const int P = out_plane();
    const int K = fan_in();
    const Eigen::Index PN = P * N;
    col_.resize(PN, K);
    // Blocks of kSampleBlock samples: their inputs stay in cache across the K taps.
    for (Eigen::Index n0 = 0; n0 < N; n0 += kSampleBlock) {
    const Eigen::Index n1 = std::min<Eigen::Index>(N, n0 + kSampleBlock);
    for (int k = 0; k < K; ++k) {
      const int ci = k / 9;
      const int ky = (k / 3) % 3;
      const int kx = k % 3;
      const Run& run = runs_[static_cast<std::size_t>(kx)];
      S* c = col_.data() + k * PN;
      for (Eigen::Index n = n0; n < n1; ++n) {
        const S* xc = x.data() + n * x.outerStride() + ci * in_h * in_w;
        S* cn = c + n * P;
        for (int oy = 0; oy < out_h; ++oy) {
          S* row = cn + oy * out_w;
          const int iy = oy * stride + ky - 1;
          if (iy < 0 || iy >= in_h) {
            for (int ox = 0; ox < out_w; ++ox) row[ox] = S{0};
            continue;
          }
          const S* src = xc + iy * in_w + run.ix0;
          for (int ox = 0; ox < run.ox0; ++ox) row[ox] = S{0};
          if (stride == 1) {
            for (int ox = run.ox0; ox < run.ox1; ++ox) row[ox] = src[ox - run.ox0];
          } else {
            for (int ox = run.ox0; ox < run.ox1; ++ox) row[ox] = src[stride * (ox - run.ox0)];
          }
          for (int ox = run.ox1; ox < out_w; ++ox) row[ox] = S{0};
        }
      }
    }
    }
    pre_.resize(PN, out_c);
    gemm(col_, W.transpose(), pre_, false);
    for (Eigen::Index n = 0; n < N; ++n) {
      S* yn = y.data() + n * y.outerStride();
      for (int co = 0; co < out_c; ++co) {
        const S* pc = pre_.data() + co * PN + n * P;
        S* yc = yn + co * P;
        const S bc = b[co];
        for (int p = 0; p < P; ++p) {
          yc[p] = pc[p] + bc;
        }
        Act<S>::tanh_n(yc, P);
      }
    }
  }

  // Accumulates dW, db; dx (in_size x N) written if non-null. Uses the im2col of the
  // last forward (call forward on the same x first).
  void backward(const CRef<S>& y, const CRef<S>& dy, Mat<S>* dx) {
    const Eigen::Index N = y.cols();
    const int P = out_plane();
    const int K = fan_in();
    const Eigen::Index PN = P * N;
    pre_.resize(PN, out_c);  // now dpreT
    for (Eigen::Index n = 0; n < N; ++n) {
      const S* yn = y.data() + n * y.outerStride();
      const S* gn = dy.data() + n * dy.outerStride();
      for (int co = 0; co < out_c; ++co) {
        S* dc = pre_.data() + co * PN + n * P;
        const S* yc = yn + co * P;
        const S* gc = gn + co * P;
        for (int p = 0; p < P; ++p) {
          dc[p] = gc[p] * (S{1} - yc[p] * yc[p]);
        }
      }
    }
    gemm(pre_.transpose(), col_, dW, true);
    db.noalias() += pre_.colwise().sum().transpose();
    if (dx == nullptr) {
      return;
    }
    dcol_.resize(PN, K);
    gemm(pre_, W, dcol_, false);
    dx->resize(in_size(), N);
    dx->setZero();
    for (Eigen::Index n0 = 0; n0 < N; n0 += kSampleBlock) {
    const Eigen::Index n1 = std::min<Eigen::Index>(N, n0 + kSampleBlock);
    for (int k = 0; k < K; ++k) {
      const int ci = k / 9;
      const int ky = (k / 3) % 3;
      const int kx = k % 3;
      const Run& run = runs_[static_cast<std::size_t>(kx)];
      const S* c = dcol_.data() + k * PN;
      for (Eigen::Index n = n0; n < n1; ++n) {
        S* dxc = dx->data() + n * in_size() + ci * in_h * in_w;
        const S* cn = c + n * P;
        for (int oy = 0; oy < out_h; ++oy) {
          const int iy = oy * stride + ky - 1;
          if (iy < 0 || iy >= in_h) {
            continue;
          }
          const S* row = cn + oy * out_w;
          S* dst = dxc + iy * in_w + run.ix0;
          if (stride == 1) {
            for (int ox = run.ox0; ox < run.ox1; ++ox) dst[ox - run.ox0] += row[ox];
          } else {
            for (int ox = run.ox0; ox < run.ox1; ++ox) dst[stride * (ox - run.ox0)] += row[ox];
          }
        }
      }
    }
    }
  }
};

}  // namespace pinpoint::nn

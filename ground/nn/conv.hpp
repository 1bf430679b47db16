// ground/nn/conv.hpp - 3x3 convolution + tanh, 'same' padding (PyTorch padding=1),
// stride 1 or 2, computed directly (no im2col) on blocks of kConvBlock samples.
//
// Shapes follow flight/shapes.hpp: out = ceil(in / stride); input pixel of output
// (oy, ox), tap (ky, kx): (oy * stride + ky - 1, ox * stride + kx - 1), zero outside.
// Weights W(co, (ci * 3 + ky) * 3 + kx) = blob.weight[((co * inC + ci) * 3 + ky) * 3 + kx]
// (row-major [out][in][ky][kx] of the flight blob).
//
// Why blocks: the policy's layers have 1-8 channels on 16 x 16 images, too thin for a
// GEMM (im2col wrote 9-72 copies of every activation and multiplied by 4-8 columns, and
// was memory-bound). With the samples innermost, every weight multiplies kConvBlock
// contiguous values, which vectorises for any shape and keeps a block of a layer's
// activations (<= 64 KiB) in cache across its taps.
// Blocked layout: block j holds samples j * kConvBlock .. + kConvBlock - 1, feature f of
// lane l at [j][f][l] (features CHW as everywhere in ground/nn). Lanes past the batch's
// last sample are zero on input; a zero output gradient there adds nothing to dW, db.
// The plain API (features x N matrices: forward(x, y), backward(y, dy, dx)) packs into
// and out of that layout; PolicyNet chains the blocked one from conv1 to conv4.
#pragma once

#include <algorithm>
#include <array>
#include <string>

#include "ground/nn/activation.hpp"
#include "ground/nn/tensor.hpp"

namespace pinpoint::nn {

// Samples per block (lanes): two AVX registers or two SSE registers per lane vector
// (16 with SSE would leave the four accumulators no registers to spare).
#if defined(__AVX2__)
inline constexpr int kConvBlock = 16;
#else
inline constexpr int kConvBlock = 8;
#endif
inline constexpr int kConvOutGroup = 4;  // output channels accumulated together in registers
// (the kernels below are written out for four; out_c is padded up to whole groups)

// Blocked buffer of `features` x N samples (zero-padded to whole blocks).
inline Eigen::Index conv_blocks(Eigen::Index n) { return (n + kConvBlock - 1) / kConvBlock; }

// x (features x N, any outer stride) -> blocked (features * kConvBlock per block), zero lanes past N.
template <class S>
void pack_blocks(const CRef<S>& x, Mat<S>& xb) {
  const Eigen::Index F = x.rows(), N = x.cols(), nb = conv_blocks(N);
  xb.resize(F * kConvBlock, nb);
  for (Eigen::Index j = 0; j < nb; ++j) {
    S* dst = xb.data() + j * F * kConvBlock;
    const Eigen::Index n0 = j * kConvBlock;
    const int lanes = static_cast<int>(std::min<Eigen::Index>(kConvBlock, N - n0));
    for (int l = 0; l < lanes; ++l) {
      const S* src = x.data() + (n0 + l) * x.outerStride();
      for (Eigen::Index f = 0; f < F; ++f) dst[f * kConvBlock + l] = src[f];
    }
    for (int l = lanes; l < kConvBlock; ++l) {
      for (Eigen::Index f = 0; f < F; ++f) dst[f * kConvBlock + l] = S{0};
    }
  }
}

// Blocked -> y (features x N, any outer stride).
template <class S>
void unpack_blocks(const Mat<S>& xb, MRef<S> y) {
  const Eigen::Index F = y.rows(), N = y.cols();
  for (Eigen::Index n = 0; n < N; ++n) {
    const S* src = xb.data() + (n / kConvBlock) * F * kConvBlock + n % kConvBlock;
    S* dst = y.data() + n * y.outerStride();
    for (Eigen::Index f = 0; f < F; ++f) dst[f] = src[f * kConvBlock];
  }
}

template <class S>
struct Conv3x3 {
  int in_c = 0, in_h = 0, in_w = 0, out_c = 0, stride = 1, out_h = 0, out_w = 0;
  Mat<S> W, dW;  // out_c x in_c*9
  Vec<S> b, db;
  std::string name, w_name, b_name;
  // Work: every weight broadcast over the lanes (column k * out_cp + co = W(co, k), zero
  // for the padding channels: a multiply from memory instead of a broadcast per use), the
  // per-lane weight-gradient and bias-gradient sums, the pre-activation gradient of one block.
  Mat<S> wl_;
  Mat<S> dw_lanes_;             // (out_cp * kConvBlock) x K
  Mat<S> db_lanes_;             // (out_cp * kConvBlock) x 1
  Mat<S> dpre_;                 // out_size * kConvBlock
  Mat<S> xb_, yb_, dyb_, dxb_;  // blocked copies for the plain API
  // Per tap (ky, kx): the output rows [oy0, oy1) and columns [ox0, ox1) whose input
  // pixel for that tap lies inside the image.
  struct Tap {
    int oy0, oy1, ox0, ox1;
  };
  std::array<Tap, 9> taps_{};
  using Lane = Eigen::Array<S, kConvBlock, 1>;
  using LaneMap = Eigen::Map<Lane>;
  using CLaneMap = Eigen::Map<const Lane>;

  Conv3x3() = default;
  Conv3x3(int inC, int H, int Wd, int outC, int s, std::string layer_name)
      : in_c(inC),
        in_h(H),
        in_w(Wd),
        out_c(outC),
        stride(s),
        out_h((H + s - 1) / s),
        out_w((Wd + s - 1) / s),
        W(Mat<S>::Zero(outC, inC * 9)),
        dW(Mat<S>::Zero(outC, inC * 9)),
        b(Vec<S>::Zero(outC)),
        db(Vec<S>::Zero(outC)),
        name(std::move(layer_name)),
        w_name(name + ".weight"),
        b_name(name + ".bias") {
    for (int ky = 0; ky < 3; ++ky) {
      for (int kx = 0; kx < 3; ++kx) {
        Tap t{0, out_h, 0, out_w};
        while (t.oy0 < out_h && t.oy0 * stride + ky - 1 < 0) ++t.oy0;
        while (t.oy1 > t.oy0 && (t.oy1 - 1) * stride + ky - 1 >= in_h) --t.oy1;
        while (t.ox0 < out_w && t.ox0 * stride + kx - 1 < 0) ++t.ox0;
        while (t.ox1 > t.ox0 && (t.ox1 - 1) * stride + kx - 1 >= in_w) --t.ox1;
        taps_[static_cast<std::size_t>(ky * 3 + kx)] = t;
      }
    }
  }

  int in_size() const { return in_c * in_h * in_w; }
  int out_plane() const { return out_h * out_w; }
  int out_size() const { return out_c * out_h * out_w; }
  int fan_in() const { return in_c * 9; }
  int out_cp() const { return (out_c + kConvOutGroup - 1) / kConvOutGroup * kConvOutGroup; }

  void collect(ParamList<S>& ps) {
    ps.push_back({w_name.c_str(), W.data(), dW.data(), W.size()});
    ps.push_back({b_name.c_str(), b.data(), db.data(), b.size()});
  }

  // x: in_size x N, y: out_size x N (written).
  void forward(const CRef<S>& x, MRef<S> y) {
    pack_blocks<S>(x, xb_);
    yb_.resize(static_cast<Eigen::Index>(out_size()) * kConvBlock, xb_.cols());
    forward_blocked(xb_.data(), yb_.data(), xb_.cols());
    unpack_blocks<S>(yb_, y);
  }

  // Accumulates dW, db; dx (in_size x N) written if non-null. Uses the input of the last
  // forward (call forward on the same x first).
  void backward(const CRef<S>& y, const CRef<S>& dy, Mat<S>* dx) {
    pack_blocks<S>(dy, dyb_);
    pack_blocks<S>(y, yb_);
    if (dx != nullptr) dxb_.resize(static_cast<Eigen::Index>(in_size()) * kConvBlock, dyb_.cols());
    backward_blocked(xb_.data(), yb_.data(), dyb_.data(), dx != nullptr ? dxb_.data() : nullptr, dyb_.cols());
    if (dx != nullptr) {
      dx->resize(in_size(), y.cols());
      unpack_blocks<S>(dxb_, *dx);
    }
  }

  // Blocked forward over nb blocks: x (in_size * kConvBlock per block), y (out_size * kConvBlock).
  void forward_blocked(const S* x, S* y, Eigen::Index nb) {
    prepare_weights();
    for (Eigen::Index j = 0; j < nb; ++j) {
      forward_block(x + j * in_size() * kConvBlock, y + j * out_size() * kConvBlock);
    }
  }

  // Blocked backward: accumulates dW, db from the layer's input x, output y and output
  // gradient dy of the same blocks; dx (may be null) written.
  void backward_blocked(const S* x, const S* y, const S* dy, S* dx, Eigen::Index nb) {
    prepare_weights();
    const int K = fan_in();
    dw_lanes_.resize(static_cast<Eigen::Index>(out_cp()) * kConvBlock, K);
    dw_lanes_.setZero();
    db_lanes_.resize(static_cast<Eigen::Index>(out_cp()) * kConvBlock, 1);
    db_lanes_.setZero();
    dpre_.resize(static_cast<Eigen::Index>(out_cp()) * out_plane() * kConvBlock, 1);
    for (Eigen::Index j = 0; j < nb; ++j) {
      backward_block(x + j * in_size() * kConvBlock, y + j * out_size() * kConvBlock, dy + j * out_size() * kConvBlock,
                     dx != nullptr ? dx + j * in_size() * kConvBlock : nullptr);
    }
    // The lanes' sums, added in lane order (a fixed order: the result depends on the
    // block size, never on the batch's split).
    for (int co = 0; co < out_c; ++co) {
      for (int k = 0; k < K; ++k) {
        const S* l = dw_lanes_.data() + k * dw_lanes_.rows() + co * kConvBlock;
        S s{0};
        for (int i = 0; i < kConvBlock; ++i) s += l[i];
        dW(co, k) += s;
      }
      const S* l = db_lanes_.data() + co * kConvBlock;
      S s{0};
      for (int i = 0; i < kConvBlock; ++i) s += l[i];
      db[co] += s;
    }
  }

 private:
  void prepare_weights() {
    const int K = fan_in();
    const int ocp = out_cp();
    wl_.resize(kConvBlock, static_cast<Eigen::Index>(K) * ocp);
    for (int k = 0; k < K; ++k) {
      for (int co = 0; co < ocp; ++co) wl_.col(k * ocp + co).setConstant(co < out_c ? W(co, k) : S{0});
    }
  }
  const S* weight_lane(Eigen::Index k, int co) const { return wl_.data() + (k * out_cp() + co) * kConvBlock; }

  // Calls f(k, q) for every tap k = (ci * 3 + ky) * 3 + kx of output pixel (oy, ox) whose
  // input pixel q = ci * in_h * in_w + iy * in_w + ix lies inside the image (the zero
  // padding adds nothing), in the order of k.
  template <class F>
  void for_each_tap(int oy, int ox, F&& f) const {
    const int inP = in_h * in_w;
    for (int ci = 0; ci < in_c; ++ci) {
      for (int ky = 0; ky < 3; ++ky) {
        const int iy = oy * stride + ky - 1;
        if (iy < 0 || iy >= in_h) continue;
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = ox * stride + kx - 1;
          if (ix < 0 || ix >= in_w) continue;
          f((ci * 3 + ky) * 3 + kx, ci * inP + iy * in_w + ix);
        }
      }
    }
  }

  // One block. acc holds kConvOutGroup channels x kConvBlock lanes in registers
  // (fixed-size Eigen arrays: explicit SIMD packets, whatever the compiler's vectoriser does).
  void forward_block(const S* x, S* y) const {
    const int P = out_plane();
    for (int g0 = 0; g0 < out_c; g0 += kConvOutGroup) {
      for (int oy = 0; oy < out_h; ++oy) {
        for (int ox = 0; ox < out_w; ++ox) {
          // Four named accumulators (not an array): GCC keeps them in registers.
          Lane a0 = Lane::Zero(), a1 = Lane::Zero(), a2 = Lane::Zero(), a3 = Lane::Zero();
          for_each_tap(oy, ox, [&](int k, int q) {
            const CLaneMap v(x + q * kConvBlock);
            const S* w = weight_lane(k, g0);
            a0 += CLaneMap(w) * v;
            a1 += CLaneMap(w + kConvBlock) * v;
            a2 += CLaneMap(w + 2 * kConvBlock) * v;
            a3 += CLaneMap(w + 3 * kConvBlock) * v;
          });
          const int p = oy * out_w + ox;
          const Lane* acc[kConvOutGroup] = {&a0, &a1, &a2, &a3};
          const int nc = std::min(kConvOutGroup, out_c - g0);
          for (int c = 0; c < nc; ++c) {
            LaneMap(y + ((g0 + c) * P + p) * kConvBlock) = *acc[c] + b[g0 + c];
          }
        }
      }
    }
    Act<S>::tanh_n(y, static_cast<long>(out_size()) * kConvBlock);
  }

  void backward_block(const S* x, const S* y, const S* dy, S* dx) {
    const int P = out_plane();
    S* dpre = pre_activation_gradient(y, dy);
    if (dx != nullptr) {
      for (long i = 0; i < static_cast<long>(in_size()) * kConvBlock; ++i) dx[i] = S{0};
    }
    for (int g0 = 0; g0 < out_c; g0 += kConvOutGroup) {
      const S* dg = dpre + g0 * P * kConvBlock;  // channel g0 + c at + c * P * kConvBlock
      accumulate_dw_group(x, dg, g0);
      if (dx != nullptr) accumulate_dx_group(dg, g0, dx);
    }
  }

  // dL/d(pre-activation) through the tanh into dpre_ (zero in the padded output channels),
  // and the bias gradient from it.
  S* pre_activation_gradient(const S* y, const S* dy) {
    const int P = out_plane();
    S* dpre = dpre_.data();
    const long n_out = static_cast<long>(out_size()) * kConvBlock;
    for (long i = 0; i < n_out; ++i) dpre[i] = dy[i] * (S{1} - y[i] * y[i]);
    for (long i = n_out; i < dpre_.size(); ++i) dpre[i] = S{0};  // the padded output channels
    for (int co = 0; co < out_c; ++co) {
      S* dbl = db_lanes_.data() + co * kConvBlock;
      for (int p = 0; p < P; ++p) {
        const S* d = dpre + (co * P + p) * kConvBlock;
        for (int l = 0; l < kConvBlock; ++l) dbl[l] += d[l];
      }
    }
    return dpre;
  }

  // dW of output channels g0 .. g0 + 3: per tap, the sum over the output pixels that see
  // it, in registers.
  void accumulate_dw_group(const S* x, const S* dg, int g0) {
    const int P = out_plane();
    const int inP = in_h * in_w;
    const Eigen::Index lanes_rows = dw_lanes_.rows();
    for (int ci = 0; ci < in_c; ++ci) {
      for (int ky = 0; ky < 3; ++ky) {
        for (int kx = 0; kx < 3; ++kx) {
          const Tap& t = taps_[static_cast<std::size_t>(ky * 3 + kx)];
          Lane a0 = Lane::Zero(), a1 = Lane::Zero(), a2 = Lane::Zero(), a3 = Lane::Zero();
          for (int oy = t.oy0; oy < t.oy1; ++oy) {
            const S* xr = x + (ci * inP + (oy * stride + ky - 1) * in_w) * kConvBlock;
            for (int ox = t.ox0; ox < t.ox1; ++ox) {
              const CLaneMap xv(xr + (ox * stride + kx - 1) * kConvBlock);
              const S* d = dg + (oy * out_w + ox) * kConvBlock;
              a0 += CLaneMap(d) * xv;
              a1 += CLaneMap(d + P * kConvBlock) * xv;
              a2 += CLaneMap(d + 2 * P * kConvBlock) * xv;
              a3 += CLaneMap(d + 3 * P * kConvBlock) * xv;
            }
          }
          S* dwl = dw_lanes_.data() + ((ci * 3 + ky) * 3 + kx) * lanes_rows + g0 * kConvBlock;
          LaneMap(dwl) += a0;
          LaneMap(dwl + kConvBlock) += a1;
          LaneMap(dwl + 2 * kConvBlock) += a2;
          LaneMap(dwl + 3 * kConvBlock) += a3;
        }
      }
    }
  }

  // dx: every output pixel's gradient (channels g0 .. g0 + 3) spread over the inputs it saw.
  void accumulate_dx_group(const S* dg, int g0, S* dx) {
    const int P = out_plane();
    for (int oy = 0; oy < out_h; ++oy) {
      for (int ox = 0; ox < out_w; ++ox) {
        const S* d = dg + (oy * out_w + ox) * kConvBlock;
        const Lane d0 = CLaneMap(d), d1 = CLaneMap(d + P * kConvBlock), d2 = CLaneMap(d + 2 * P * kConvBlock),
                   d3 = CLaneMap(d + 3 * P * kConvBlock);
        for_each_tap(oy, ox, [&](int k, int q) {
          const S* w = weight_lane(k, g0);
          LaneMap(dx + q * kConvBlock) += CLaneMap(w) * d0 + CLaneMap(w + kConvBlock) * d1 +
                                          CLaneMap(w + 2 * kConvBlock) * d2 + CLaneMap(w + 3 * kConvBlock) * d3;
        });
      }
    }
  }
};

}  // namespace pinpoint::nn

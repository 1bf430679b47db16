// ground/nn/policy_net.hpp - the CNN-GRU policy of spec section 5, batched over windows
// of T steps x B sequences, with its backward pass. It computes the function of the
// flight module's policy_step (flight/policy.hpp) on normalised inputs:
//   image u (kImagePixels x TB, row-major pixels, u = (p - offset) * scale),
//   vector u (kVectorInputs x TB: altitude, vertical velocity, normalised, then the
//   context of flight::PolicyContext, then the terminal altitude), of which the vector
//   branch reads the first 2 (no context: the networks before weight format 4), 8 (the
//   previous command and the sun: formats 4 and 5), 9 (and the acceleration residual:
//   format 6) or all 10 (and the terminal altitude: format 7),
//   conv1..conv4 (tanh) -> x[0..127] (CHW flat), vec fc 2|8|9|10 -> 16 tanh -> x[128..143],
//   GRU 144 -> 73, fc1 30 tanh, fc2 30 tanh, fc3 3 linear = the action mean.
// Layer dimensions come from the flight module's shapes.hpp.
//
// PolicyNet(false) is the image-mode ablation of the paper's meta-learning claim (the
// counterpart of StatePolicyNet's): the GRU replaced by a feed-forward layer of equal
// width (144 -> 73, tanh) that keeps nothing from one step to the next; h0 and keep are
// then ignored and hidden() is that layer's output. It trains and flies in-process only:
// the flight module is the CNN-GRU, so it has no flight blob.
#pragma once

#include "ground/nn/conv.hpp"
#include "ground/nn/dense.hpp"
#include "ground/nn/gru.hpp"
#include "ground/nn/tensor.hpp"
#include "pinpoint/flight/shapes.hpp"

namespace pinpoint::nn {

namespace fl = pinpoint::flight;

template <class S>
struct PolicyNet {
  static constexpr int kPixels = fl::kImagePixels;
  static constexpr int kGruIn = fl::kGruInputs;
  static constexpr int kHidden = fl::kGruHidden;
  static constexpr int kActions = fl::kActions;

  Conv3x3<S> conv1{1, fl::Conv1::kInH, fl::Conv1::kInW, fl::Conv1::kOutC, 1, "conv1"};
  Conv3x3<S> conv2{fl::Conv2::kInC, fl::Conv2::kInH, fl::Conv2::kInW, fl::Conv2::kOutC, 2, "conv2"};
  Conv3x3<S> conv3{fl::Conv3::kInC, fl::Conv3::kInH, fl::Conv3::kInW, fl::Conv3::kOutC, 1, "conv3"};
  Conv3x3<S> conv4{fl::Conv4::kInC, fl::Conv4::kInH, fl::Conv4::kInW, fl::Conv4::kOutC, 2, "conv4"};
  Dense<S> vec{fl::kAltimeterInputs, fl::kVectorFeatures, Activation::kTanh, "vec"};
  Gru<S> gru{kGruIn, kHidden, "gru"};
  Dense<S> fc1{kHidden, fl::kFc1, Activation::kTanh, "fc1"};
  Dense<S> fc2{fl::kFc1, fl::kFc2, Activation::kTanh, "fc2"};
  Dense<S> fc3{fl::kFc2, kActions, Activation::kLinear, "fc3"};
  Dense<S> ff{1, 1, Activation::kTanh, "ff"};  // the GRU's stand-in when !recurrent
  bool recurrent = true;

  PolicyNet() = default;
  // The vector branch's width: the altimeter's 2, then the context's first 6 (the
  // previous command and the sun), then its acceleration residual, then the terminal
  // altitude. Each flag needs the one before (the inputs are a prefix).
  static constexpr int kWithoutResidual = fl::kAltimeterInputs + 6;
  static constexpr int kWithoutTerminal = fl::kTerminalInput;
  static constexpr int vector_width(bool context, bool residual, bool terminal) {
    if (!context) return fl::kAltimeterInputs;
    if (!residual) return kWithoutResidual;
    return terminal ? fl::kVectorInputs : kWithoutTerminal;
  }
  static constexpr bool valid_vector_width(long w) {
    return w == fl::kAltimeterInputs || w == kWithoutResidual || w == kWithoutTerminal || w == fl::kVectorInputs;
  }
  explicit PolicyNet(bool is_recurrent, bool context = false, bool residual = false, bool terminal = false)
      : vec(vector_width(context, residual, terminal), fl::kVectorFeatures, Activation::kTanh, "vec"),
        ff(is_recurrent ? 1 : kGruIn, is_recurrent ? 1 : kHidden, Activation::kTanh, "ff"),
        recurrent(is_recurrent) {}
  // From the vector branch's width (one of valid_vector_width's).
  static PolicyNet with_vector_width(bool is_recurrent, int vector_inputs) {
    return PolicyNet(is_recurrent, vector_inputs > fl::kAltimeterInputs, vector_inputs >= kWithoutTerminal,
                     vector_inputs == fl::kVectorInputs);
  }
  bool context() const { return vec.in() > fl::kAltimeterInputs; }
  bool residual() const { return vec.in() >= kWithoutTerminal; }
  bool terminal() const { return vec.in() == fl::kVectorInputs; }

  // Forward record and work buffers. The CNN runs on blocked copies (conv.hpp): the
  // image, conv1..4 outputs and their gradients, samples innermost.
  Mat<S> img_b_, a1_, a2_, a3_, a4_;
  Mat<S> da4_;
  Mat<S> x_;  // GRU input: [conv4 out; vec features] (144 x TB)
  Mat<S> h_;  // GRU outputs (73 x TB)
  Mat<S> f1_, f2_, mean_;
  Mat<S> df2_, df1_, dh_, dx_, da3_, da2_, da1_;
  int h0_cols_ = 0;  // B of the last forward (the ablation's zero dh0)

  static_assert(fl::kImageFeatures == fl::Conv4::kOutSize, "conv4 flattening");

  void collect(ParamList<S>& ps) {
    conv1.collect(ps);
    conv2.collect(ps);
    conv3.collect(ps);
    conv4.collect(ps);
    vec.collect(ps);
    if (recurrent) {
      gru.collect(ps);
    } else {
      ff.collect(ps);
    }
    fc1.collect(ps);
    fc2.collect(ps);
    fc3.collect(ps);
  }

  // image: kPixels x TB, vecin: kVectorInputs x TB, h0: 73 x B, keep: T x B (gru.hpp).
  // Returns the action mean (3 x TB); hidden() the GRU outputs (73 x TB).
  const Mat<S>& forward(const CRef<S>& image, const CRef<S>& vecin, const CRef<S>& h0, const CRef<S>& keep, int T,
                        int B) {
    const Eigen::Index TB = image.cols();
    h0_cols_ = B;
    pack_blocks<S>(image, img_b_);
    const Eigen::Index nb = img_b_.cols();
    a1_.resize(static_cast<Eigen::Index>(conv1.out_size()) * kConvBlock, nb);
    a2_.resize(static_cast<Eigen::Index>(conv2.out_size()) * kConvBlock, nb);
    a3_.resize(static_cast<Eigen::Index>(conv3.out_size()) * kConvBlock, nb);
    a4_.resize(static_cast<Eigen::Index>(conv4.out_size()) * kConvBlock, nb);
    x_.resize(kGruIn, TB);
    h_.resize(kHidden, TB);
    f1_.resize(fc1.out(), TB);
    f2_.resize(fc2.out(), TB);
    mean_.resize(kActions, TB);
    conv1.forward_blocked(img_b_.data(), a1_.data(), nb);
    conv2.forward_blocked(a1_.data(), a2_.data(), nb);
    conv3.forward_blocked(a2_.data(), a3_.data(), nb);
    conv4.forward_blocked(a3_.data(), a4_.data(), nb);
    unpack_blocks<S>(a4_, x_.topRows(fl::kImageFeatures));
    vec.forward(vecin.topRows(vec.in()), x_.bottomRows(fl::kVectorFeatures));
    if (recurrent) {
      gru.forward(x_, h0, keep, T, B, h_);
    } else {
      ff.forward(x_, h_);
    }
    fc1.forward(h_, f1_);
    fc2.forward(f1_, f2_);
    fc3.forward(f2_, mean_);
    return mean_;
  }

  const Mat<S>& hidden() const { return h_; }

  // dmean: 3 x TB; dh_extra (73 x TB, may be null): a gradient on the GRU outputs from
  // elsewhere (the trainer's auxiliary state head), added to the one through fc1.
  // Call after forward() on the same inputs. Accumulates every parameter gradient; dh0 (73 x B) written if non-null.
  void backward(const CRef<S>& vecin, const CRef<S>& dmean, Mat<S>* dh0, const Mat<S>* dh_extra = nullptr) {
    fc3.backward(f2_, mean_, dmean, &df2_);
    fc2.backward(f1_, f2_, df2_, &df1_);
    fc1.backward(h_, f1_, df1_, &dh_);
    if (dh_extra != nullptr) dh_ += *dh_extra;
    if (recurrent) {
      gru.backward(x_, dh_, &dx_, dh0);
    } else {
      ff.backward(x_, h_, dh_, &dx_);
      if (dh0 != nullptr) dh0->setZero(kHidden, h0_cols_);
    }
    vec.backward(vecin.topRows(vec.in()), x_.bottomRows(fl::kVectorFeatures), dx_.bottomRows(fl::kVectorFeatures),
                 nullptr);
    pack_blocks<S>(dx_.topRows(fl::kImageFeatures), da4_);
    const Eigen::Index nb = da4_.cols();
    da3_.resize(a3_.rows(), nb);
    da2_.resize(a2_.rows(), nb);
    da1_.resize(a1_.rows(), nb);
    conv4.backward_blocked(a3_.data(), a4_.data(), da4_.data(), da3_.data(), nb);
    conv3.backward_blocked(a2_.data(), a3_.data(), da3_.data(), da2_.data(), nb);
    conv2.backward_blocked(a1_.data(), a2_.data(), da2_.data(), da1_.data(), nb);
    conv1.backward_blocked(img_b_.data(), a1_.data(), da1_.data(), nullptr, nb);
  }
};

}  // namespace pinpoint::nn

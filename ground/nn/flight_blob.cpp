#include "ground/nn/flight_blob.hpp"

namespace pinpoint::nn {

namespace {

// Eigen W(o, i) (column-major) <-> blob row-major [o][i]. A network narrower than the
// blob's rows (the vector branch of a network trained without the context inputs) fills
// the first columns; the rest are zero, which leaves the flight sums bit for bit those of
// the narrower network (policy.hpp, PolicyContext).
template <class Layer>
void put(const Mat<float>& W, const Vec<float>& b, Layer& dst) {
  static_assert(Layer::kWeights > 0, "layer");
  const Eigen::Index rows = W.rows();
  const Eigen::Index stride = Layer::kWeights / rows;
  for (Eigen::Index o = 0; o < rows; ++o) {
    for (Eigen::Index i = 0; i < stride; ++i) {
      dst.weight[o * stride + i] = i < W.cols() ? W(o, i) : 0.0f;
    }
  }
  for (Eigen::Index o = 0; o < b.size(); ++o) {
    dst.bias[o] = b[o];
  }
}

// The inverse of put; false when a column the network has no room for is not zero.
template <class Layer>
bool get(const Layer& src, Mat<float>& W, Vec<float>& b) {
  const Eigen::Index rows = W.rows();
  const Eigen::Index stride = Layer::kWeights / rows;
  bool fits = true;
  for (Eigen::Index o = 0; o < rows; ++o) {
    for (Eigen::Index i = 0; i < stride; ++i) {
      const float v = src.weight[o * stride + i];
      if (i < W.cols()) {
        W(o, i) = v;
      } else {
        fits = fits && v == 0.0f;
      }
    }
  }
  for (Eigen::Index o = 0; o < b.size(); ++o) {
    b[o] = src.bias[o];
  }
  return fits;
}

}  // namespace

void to_flight_blob(const PolicyNet<float>& net, const pinpoint::flight::Normalisation& norm,
                    pinpoint::flight::WeightBlobF32& blob) {
  static_assert(pinpoint::flight::Conv1::kWeights == 4 * 1 * 9, "conv1 layout");
  blob.norm = norm;
  put(net.conv1.W, net.conv1.b, blob.conv1);
  put(net.conv2.W, net.conv2.b, blob.conv2);
  put(net.conv3.W, net.conv3.b, blob.conv3);
  put(net.conv4.W, net.conv4.b, blob.conv4);
  put(net.vec.W, net.vec.b, blob.vec);
  put(net.gru.W_ih, net.gru.b_ih, blob.gru_ih);
  put(net.gru.W_hh, net.gru.b_hh, blob.gru_hh);
  put(net.fc1.W, net.fc1.b, blob.fc1);
  put(net.fc2.W, net.fc2.b, blob.fc2);
  put(net.fc3.W, net.fc3.b, blob.fc3);
  pinpoint::flight::finalise_blob(blob);
}

void put_readout(const Mlp<float>& readout, pinpoint::flight::WeightBlobF32& blob) {
  put(readout.layers.at(0).W, readout.layers.at(0).b, blob.est1);
  put(readout.layers.at(1).W, readout.layers.at(1).b, blob.est2);
  blob.estimate = 1u;
  pinpoint::flight::finalise_blob(blob);
}

bool from_flight_blob(const pinpoint::flight::WeightBlobF32& blob, PolicyNet<float>& net) {
  bool fits = get(blob.conv1, net.conv1.W, net.conv1.b);
  fits = get(blob.conv2, net.conv2.W, net.conv2.b) && fits;
  fits = get(blob.conv3, net.conv3.W, net.conv3.b) && fits;
  fits = get(blob.conv4, net.conv4.W, net.conv4.b) && fits;
  fits = get(blob.vec, net.vec.W, net.vec.b) && fits;
  fits = get(blob.gru_ih, net.gru.W_ih, net.gru.b_ih) && fits;
  fits = get(blob.gru_hh, net.gru.W_hh, net.gru.b_hh) && fits;
  fits = get(blob.fc1, net.fc1.W, net.fc1.b) && fits;
  fits = get(blob.fc2, net.fc2.W, net.fc2.b) && fits;
  fits = get(blob.fc3, net.fc3.W, net.fc3.b) && fits;
  return fits;
}

}  // namespace pinpoint::nn

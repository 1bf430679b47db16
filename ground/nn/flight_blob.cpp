#include "ground/nn/flight_blob.hpp"

namespace pinpoint::nn {

namespace {

// Eigen W(o, i) (column-major) <-> blob row-major [o][i].
template <class Layer>
void put(const Mat<float>& W, const Vec<float>& b, Layer& dst) {
  static_assert(Layer::kWeights > 0, "layer");
  const Eigen::Index rows = W.rows();
  const Eigen::Index cols = W.cols();
  for (Eigen::Index o = 0; o < rows; ++o) {
    for (Eigen::Index i = 0; i < cols; ++i) {
      dst.weight[o * cols + i] = W(o, i);
    }
  }
  for (Eigen::Index o = 0; o < b.size(); ++o) {
    dst.bias[o] = b[o];
  }
}

template <class Layer>
void get(const Layer& src, Mat<float>& W, Vec<float>& b) {
  const Eigen::Index rows = W.rows();
  const Eigen::Index cols = W.cols();
  for (Eigen::Index o = 0; o < rows; ++o) {
    for (Eigen::Index i = 0; i < cols; ++i) {
      W(o, i) = src.weight[o * cols + i];
    }
  }
  for (Eigen::Index o = 0; o < b.size(); ++o) {
    b[o] = src.bias[o];
  }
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

void from_flight_blob(const pinpoint::flight::WeightBlobF32& blob, PolicyNet<float>& net) {
  get(blob.conv1, net.conv1.W, net.conv1.b);
  get(blob.conv2, net.conv2.W, net.conv2.b);
  get(blob.conv3, net.conv3.W, net.conv3.b);
  get(blob.conv4, net.conv4.W, net.conv4.b);
  get(blob.vec, net.vec.W, net.vec.b);
  get(blob.gru_ih, net.gru.W_ih, net.gru.b_ih);
  get(blob.gru_hh, net.gru.W_hh, net.gru.b_hh);
  get(blob.fc1, net.fc1.W, net.fc1.b);
  get(blob.fc2, net.fc2.W, net.fc2.b);
  get(blob.fc3, net.fc3.W, net.fc3.b);
}

}  // namespace pinpoint::nn

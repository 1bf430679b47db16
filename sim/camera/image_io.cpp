#include "sim/camera/image_io.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.hpp"

namespace pinpoint {

void standardise_frame(const float* in, int n, float* out) {
  double s = 0.0, s2 = 0.0;
  for (int k = 0; k < n; ++k) s += in[k];
  const double mean = n > 0 ? s / n : 0.0;
  for (int k = 0; k < n; ++k) s2 += (in[k] - mean) * (in[k] - mean);
  const double sd = std::max(n > 0 ? std::sqrt(s2 / n) : 0.0, 1e-3);
  for (int k = 0; k < n; ++k) out[k] = static_cast<float>((in[k] - mean) / sd);
}

void write_png(const std::string& path, const float* pixels, int size, int scale) {
  cv::Mat img(size, size, CV_8UC1);
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) {
      const float v = std::clamp(pixels[static_cast<size_t>(i) * size + j], 0.0f, 1.0f);
      img.at<unsigned char>(i, j) = static_cast<unsigned char>(std::lround(v * 255.0f));
    }
  }
  if (scale > 1) {
    cv::Mat big;
    cv::resize(img, big, cv::Size(size * scale, size * scale), 0, 0, cv::INTER_NEAREST);
    img = big;
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write PNG (" + e.what() + ")");
  }
  if (!ok) throw InputError(path + ": cannot write PNG");
}

}  // namespace pinpoint

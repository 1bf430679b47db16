#include "nav/reference_map.hpp"

#include <gtest/gtest.h>
#include <cmath>

#include "nav_test_world.hpp"

using namespace pinpoint;

// Flat ground of uniform albedo seen from nadir is the exposure everywhere (up to the
// second-order term of the radiance map's view expansion).
TEST(ReferenceMap, FlatGroundIsTheExposure) {
  const auto w = nav_test::make_small_world(true, 300.0);
  ASSERT_GE(w.map->levels(), 5);
  for (int l = 0; l < w.map->levels(); ++l) {
    const nav::MapLevel& m = w.map->level(l);
    EXPECT_DOUBLE_EQ(m.res_m, 2.0 * (1 << l));
    double lo, hi;
    cv::minMaxLoc(m.image, &lo, &hi);
    EXPECT_NEAR(lo, 0.5, 2e-3) << l;
    EXPECT_NEAR(hi, 0.5, 2e-3) << l;
  }
}

// Coarser levels are exact 2 x 2 means of the finer ones (where nothing is clamped), and
// a nadir frame's pixel matches the map over the same ground box.
TEST(ReferenceMap, PyramidMeansAndAgreementWithAFrame) {
  const auto w = nav_test::make_small_world(false, 600.0);
  for (int l = 1; l < 4; ++l) {
    const cv::Mat& fine = w.map->level(l - 1).image;
    const cv::Mat& coarse = w.map->level(l).image;
    double worst = 0.0;
    for (int p = 0; p < coarse.rows; ++p) {
      for (int q = 0; q < coarse.cols; ++q) {
        const float a = fine.at<float>(2 * p, 2 * q), b = fine.at<float>(2 * p, 2 * q + 1);
        const float c = fine.at<float>(2 * p + 1, 2 * q), d = fine.at<float>(2 * p + 1, 2 * q + 1);
        if (std::max({a, b, c, d}) >= 1.0f || std::min({a, b, c, d}) <= 0.0f) continue;
        worst = std::max(worst, std::abs(0.25 * (a + b + c + d) - coarse.at<float>(p, q)));
      }
    }
    EXPECT_LT(worst, 1e-5) << l;
  }
  // A 64 px frame 400 m above the ground: 4.5 m pixels. Its central pixels against the
  // map's level-1 (4 m) box means at the same ground points: correlated, same level.
  const PinholeCamera cam{64, 50.0, 36.0};
  std::vector<float> img;
  w.renderer->render(Vec3(3.0, -5.0, -600.0), cam, img);
  const nav::MapLevel& m = w.map->level(1);
  double sum_f = 0, sum_m = 0, n = 0;
  for (int i = 24; i < 40; ++i) {
    for (int j = 24; j < 40; ++j) {
      const double x = 3.0 + (j + 0.5 - 32) * 0.72 * 400 / 64, y = -5.0 + (32 - i - 0.5) * 0.72 * 400 / 64;
      sum_f += img[static_cast<size_t>(i) * 64 + j];
      sum_m += m.image.at<float>(static_cast<int>((y - m.y0_m) / m.res_m), static_cast<int>((x - m.x0_m) / m.res_m));
      ++n;
    }
  }
  EXPECT_NEAR(sum_f / n, sum_m / n, 0.02);
}

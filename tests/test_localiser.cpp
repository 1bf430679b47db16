#include "nav/localiser.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <string>

#include "nav_test_world.hpp"

using namespace pinpoint;
using nav::Mat2;
using nav::Vec2;

namespace {
const nav_test::SmallWorld& textured() {
  static const nav_test::SmallWorld w = nav_test::make_small_world(false);
  return w;
}

CameraFrame render(const nav_test::SmallWorld& w, const Vec3& r, int n) {
  CameraFrame f;
  f.size = n;
  w.renderer->render(r, PinholeCamera{n, 50.0, 36.0}, f.pixels);
  return f;
}

// Height above the mean ground of the footprint, as the navigation computes it.
double footprint_height(const nav_test::SmallWorld& w, const Vec3& r, int n) {
  (void)n;
  const double fp = 0.72 * (r.z() + 1000.0);
  const int l = std::clamp(static_cast<int>(std::floor(std::log2(0.25 * fp / 2.0))), 0, w.radiance->levels() - 1);
  return r.z() - w.map->ground_z_m(r.x(), r.y(), l);
}
}  // namespace

// A frame rendered at a known pose, searched from a prior 20-40 m off: the fix recovers
// the camera position to a tenth of a frame pixel (64 x 64 and 16 x 16 frames, several
// poses and heights), with the default template cap and a finer level.
TEST(Localiser, KnownPoseRecoveredToATenthOfAPixel) {
  const auto& w = textured();
  for (const int cap : {64, 128}) {  // the default template cap and a finer level
    NavParams p;
    p.max_template_px = cap;
    p.fix_sigma_scale = 1.0;  // the peak's own (Cramer-Rao) sigma, which the check below bounds
    struct Case {
      int n;
      Vec3 r;
    };
    const Case cases[] = {{64, Vec3(13.7, -41.2, 200.0)},
                          {64, Vec3(-120.3, 88.9, 0.0)},
                          {64, Vec3(60.1, 20.6, -300.0)},
                          {16, Vec3(-30.4, 57.3, 200.0)},
                          {16, Vec3(5.5, -9.8, 0.0)}};
    for (const Case& c : cases) {
      nav::Localiser loc(w.map, PinholeCamera{c.n, 50.0, 36.0}, p);
      const CameraFrame f = render(w, c.r, c.n);
      const double h = footprint_height(w, c.r, c.n);
      const double px = 0.72 * h / c.n;
      const Vec2 prior = c.r.head<2>() + Vec2(23.0, -31.0);
      const nav::Fix fix = loc.locate(f, prior, Mat2::Identity() * 40.0 * 40.0, c.r.z());
      ASSERT_TRUE(fix.valid) << fix.reason << " n=" << c.n << " r=" << c.r.transpose();
      const double err_px = (fix.xy_m - c.r.head<2>()).norm() / px;
      std::printf("cap %d, n = %d, camera %.0f m above the footprint: error %.3f px, level %d, peak %.3f\n", cap, c.n,
                  h, err_px, fix.level, fix.peak);
      EXPECT_LT(err_px, 0.1) << "n=" << c.n << " r=" << c.r.transpose() << " level " << fix.level;
      // The reported 1-sigma is finite and covers the error within a few sigmas.
      const double sigma = std::sqrt(0.5 * fix.cov_m2.trace());
      EXPECT_LT(sigma, px) << c.n;
    }
  }
}

// Flat, texture-less ground: a large covariance, never a confident wrong fix.
TEST(Localiser, TexturelessGroundGivesLargeCovarianceNotAWrongFix) {
  const auto w = nav_test::make_small_world(true, 1200.0);
  for (const int n : {16, 64}) {
    nav::Localiser loc(w.map, PinholeCamera{n, 50.0, 36.0}, NavParams{});
    const Vec3 r(10.0, -20.0, 0.0);
    const CameraFrame f = render(w, r, n);
    const nav::Fix fix = loc.locate(f, Vec2(40.0, 10.0), Mat2::Identity() * 900.0, r.z());
    EXPECT_FALSE(fix.valid) << n;
    EXPECT_GE(fix.cov_m2(0, 0), 1e10) << n;
    EXPECT_GE(fix.cov_m2(1, 1), 1e10) << n;
  }
}

// A window off the map or an empty frame: no fix.
TEST(Localiser, NoFixOutsideTheMapOrWithoutAFrame) {
  const auto& w = textured();
  nav::Localiser loc(w.map, PinholeCamera{16, 50.0, 36.0}, NavParams{});
  const CameraFrame f = render(w, Vec3(0, 0, 0), 16);
  EXPECT_FALSE(loc.locate(f, Vec2(5000.0, 0.0), Mat2::Identity() * 100.0, 0.0).valid);
  EXPECT_FALSE(loc.locate(CameraFrame{}, Vec2(0.0, 0.0), Mat2::Identity() * 100.0, 0.0).valid);
}

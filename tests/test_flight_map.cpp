// The flight module's TRN map (nav/flight_map.hpp) and its matcher (flight/trn.hpp)
// against the ground's reference (nav/localiser.hpp) on the same rendered frames.
#include "nav/flight_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "nav/localiser.hpp"
#include "nav_test_world.hpp"

using namespace pinpoint;

namespace {
const nav_test::SmallWorld& textured() {
  static const nav_test::SmallWorld w = nav_test::make_small_world(false);
  return w;
}
// A second ground: another terrain seed (other craters, boulders and relief).
const nav_test::SmallWorld& textured_other() {
  static const nav_test::SmallWorld w = nav_test::make_small_world(false, 1500.0, CameraParams{}, 7);
  return w;
}

// Descents that start within 300 m of the target, up to 1.2 km above it (the small world
// is 3 km across).
Config small_config() {
  Config c;
  c.initial.r_min_m = Vec3(-300.0, -300.0, 0.0);
  c.initial.r_max_m = Vec3(300.0, 300.0, 200.0);
  return c;
}
}  // namespace

TEST(FlightMap, LevelsAreTheReferenceMapsPixels) {
  const auto& w = textured();
  const auto b = nav::build_flight_map(*w.map, small_config());
  ASSERT_EQ(flight::trn_map_valid(*b), flight::TrnMapStatus::kOk);
  ASSERT_EQ(b->levels, 4u);
  for (std::uint32_t l = 0; l < b->levels; ++l) {
    const flight::TrnMapLevel& lv = b->level[l];
    const nav::MapLevel& ref = w.map->level(static_cast<int>(l) + 3);
    EXPECT_FLOAT_EQ(lv.res_m, static_cast<float>(16 << l));
    EXPECT_LE(lv.x0_m, -1000.0f) << l;
    EXPECT_GE(lv.x0_m + lv.cols * lv.res_m, 1000.0f) << l;
    for (std::uint32_t p = 0; p < lv.rows; p += 7) {
      for (std::uint32_t q = 0; q < lv.cols; q += 5) {
        const int rp = static_cast<int>(std::lround((lv.y0_m - ref.y0_m) / ref.res_m)) + static_cast<int>(p);
        const int rq = static_cast<int>(std::lround((lv.x0_m - ref.x0_m) / ref.res_m)) + static_cast<int>(q);
        EXPECT_NEAR(b->radiance[lv.offset + p * lv.cols + q] / 255.0, ref.image.at<float>(rp, rq), 0.5 / 255.0 + 1e-6);
        const float x = lv.x0_m + (q + 0.5f) * lv.res_m, y = lv.y0_m + (p + 0.5f) * lv.res_m;
        EXPECT_NEAR(flight::trn_ground_z(*b, static_cast<int>(l), x, y),
                    w.map->ground_z_m(x, y, static_cast<int>(l) + 3), 0.51 * lv.height_step_m + 1e-3);
      }
    }
  }
}

// The same 16 x 16 frames (the matcher's defaults are the [nav] table's and the default
// camera's), the same prediction 39 m off: the embedded matcher's error is
// within twice the ground localiser's over the poses (its template is capped at 32 map
// pixels of 16 m or more where the ground's goes to 64 pixels of 2 m posts and up).
namespace {
void matcher_within_twice_the_ground_localiser(const nav_test::SmallWorld& w) {
  const Config c = small_config();
  const auto b = nav::build_flight_map(*w.map, c);
  auto scratch = std::make_unique<flight::TrnScratch>();
  const PinholeCamera cam{16, 50.0, 36.0};
  nav::Localiser loc(w.map, cam, c.nav);
  const Vec3 poses[] = {Vec3(13.7, -41.2, 200.0), Vec3(-120.3, 88.9, 0.0),  Vec3(60.1, 20.6, -300.0),
                        Vec3(-30.4, 57.3, 150.0), Vec3(250.5, -9.8, 100.0), Vec3(-210.0, -180.0, 50.0)};
  double sum_flight = 0.0, sum_ground = 0.0;
  for (const Vec3& r : poses) {
    CameraFrame f;
    f.size = 16;
    w.renderer->render(r, cam, f.pixels);
    const nav::Vec2 prior = r.head<2>() + nav::Vec2(23.0, -31.0);
    const nav::Fix g = loc.locate(f, prior, nav::Mat2::Identity() * 40.0 * 40.0, r.z());
    const flight::TrnFix e =
        flight::trn_locate(*b, flight::TrnConfig{}, f.pixels.data(), static_cast<float>(prior.x()),
                           static_cast<float>(prior.y()), 1600.0f, 1600.0f, static_cast<float>(r.z()), *scratch);
    ASSERT_TRUE(g.valid) << g.reason;
    ASSERT_TRUE(e.valid) << "reason " << e.reason << " at " << r.transpose();
    const double eg = (g.xy_m - r.head<2>()).norm();
    const double ef = std::hypot(e.x_m - r.x(), e.y_m - r.y());
    std::printf("camera at z %.0f m: ground %.2f m (level %d), embedded %.2f m (level %d, peak %.3f, sigma %.1f m)\n",
                r.z(), eg, g.level, ef, e.level, e.peak, std::sqrt(0.5 * (e.cov_xx + e.cov_yy)));
    EXPECT_LT(ef, 3.0 * std::sqrt(0.5 * (e.cov_xx + e.cov_yy)) + 1.0) << "the stated sigma covers the error";
    sum_flight += ef;
    sum_ground += eg;
  }
  std::printf("mean error: ground %.2f m, embedded %.2f m\n", sum_ground / 6, sum_flight / 6);
  EXPECT_LT(sum_flight, 2.0 * sum_ground);
}
}  // namespace

TEST(FlightMap, EmbeddedMatcherWithinTwiceTheGroundLocaliser) { matcher_within_twice_the_ground_localiser(textured()); }

TEST(FlightMap, EmbeddedMatcherWithinTwiceTheGroundLocaliserOnASecondTerrain) {
  matcher_within_twice_the_ground_localiser(textured_other());
}

#include "sim/camera/photometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "sim/camera/renderer.hpp"
#include "sim/terrain/procedural.hpp"

using namespace pinpoint;

namespace {
std::shared_ptr<const Terrain> flat_terrain(double half_m, double post_m, double z_m) {
  HeightField f;
  f.cols = f.rows = static_cast<int>(2 * half_m / post_m) + 1;
  f.post_m = post_m;
  f.x0_m = f.y0_m = -half_m;
  f.z_m.assign(static_cast<size_t>(f.rows) * f.cols, static_cast<float>(z_m));
  return std::make_shared<const Terrain>(std::move(f));
}
}  // namespace

TEST(Photometry, SunDirection) {
  const Vec3 s = sun_direction(30.0, 90.0);
  EXPECT_NEAR(s.norm(), 1.0, 1e-15);
  EXPECT_NEAR(s.z(), 0.5, 1e-15);
  EXPECT_NEAR(s.x(), 0.0, 1e-15);
  EXPECT_NEAR(s.y(), std::sqrt(3.0) / 2.0, 1e-15);
}

TEST(Photometry, LommelSeeliger) {
  EXPECT_DOUBLE_EQ(lommel_seeliger(0.5, 1.0), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(lommel_seeliger(1.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(lommel_seeliger(0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(lommel_seeliger(-0.1, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(lommel_seeliger(0.5, -0.1), 0.0);
  // Exposure: flat ground at nadir gives the configured value for any sun.
  CameraParams p;
  p.sun_elevation_deg = 17.0;
  const Photometry ph = Photometry::from(p);
  EXPECT_NEAR(ph.radiance(Vec3::UnitZ(), Vec3::UnitZ(), 1.0), p.exposure, 1e-12);
}

// A flat plane under a known sun: every pixel is the pixel average of the closed form
// exposure * f(mu0, cos theta) / f(mu0, 1), theta the view angle from nadir.
TEST(Photometry, FlatPlaneMatchesTheClosedFormOnBothPaths) {
  const auto t = flat_terrain(300.0, 2.0, -1000.0);
  CameraParams p;
  p.sun_elevation_deg = 25.0;
  p.sun_azimuth_deg = 40.0;
  p.reference_samples = 6;
  const PinholeCamera cam{16, 50.0, 36.0};
  const Vec3 r(5.0, -3.0, -200.0);  // 800 m above the plane: footprint 576 m
  std::vector<float> ref, fast;
  make_renderer("reference", t, p)->render(r, cam, ref);
  make_renderer("fast", t, p, nullptr, 1)->render(r, cam, fast);
  const double mu0 = std::sin(25.0 * M_PI / 180.0);
  double worst_ref = 0.0, worst_fast = 0.0;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 16; ++j) {
      double sum = 0.0;
      const int q = 32;  // quadrature of the closed form over the pixel
      for (int a = 0; a < q; ++a) {
        for (int b = 0; b < q; ++b) {
          const double tx = cam.tx_edge(j + (b + 0.5) / q), ty = cam.ty_edge(i + (a + 0.5) / q);
          const double mu = 1.0 / std::sqrt(1.0 + tx * tx + ty * ty);
          sum += p.exposure * lommel_seeliger(mu0, mu) / lommel_seeliger(mu0, 1.0);
        }
      }
      const double expect = sum / (q * q);
      worst_ref = std::max(worst_ref, std::abs(ref[static_cast<size_t>(i) * 16 + j] - expect));
      worst_fast = std::max(worst_fast, std::abs(fast[static_cast<size_t>(i) * 16 + j] - expect));
    }
  }
  EXPECT_LT(worst_ref, 2e-4);   // sampling of a smooth function
  EXPECT_LT(worst_fast, 1e-3);  // first-order expansion in the view direction
  // Limb darkening goes the right way: Lommel-Seeliger brightens off nadir.
  EXPECT_GT(ref[0], ref[7 * 16 + 7]);
}

// The other laws: Lambert has no view dependence (a flat plane renders uniform), lunar-
// Lambert sits between it and Lommel-Seeliger; both paths against the closed form.
TEST(Photometry, LambertAndLunarLambertFlatPlanes) {
  EXPECT_NEAR(mcewen_lunar_lambert_l(0.0), 1.0, 1e-15);
  EXPECT_NEAR(mcewen_lunar_lambert_l(60.0), 1.0 - 1.14 + 0.8712 - 0.31536, 1e-12);
  const auto t = flat_terrain(300.0, 2.0, -1000.0);
  for (const std::string law : {"lambert", "lunar-lambert"}) {
    CameraParams p;
    p.photometry = law;
    p.sun_elevation_deg = 25.0;
    p.sun_azimuth_deg = 40.0;
    p.reference_samples = 6;
    const Photometry ph = Photometry::from(p);
    EXPECT_NEAR(ph.radiance(Vec3::UnitZ(), Vec3::UnitZ(), 1.0), p.exposure, 1e-12) << law;
    const PinholeCamera cam{16, 50.0, 36.0};
    const Vec3 r(5.0, -3.0, -200.0);
    std::vector<float> ref, fast;
    make_renderer("reference", t, p)->render(r, cam, ref);
    make_renderer("fast", t, p, nullptr, 1)->render(r, cam, fast);
    const double mu0 = std::sin(25.0 * M_PI / 180.0);
    double worst_ref = 0.0, worst_fast = 0.0;
    for (int i = 0; i < 16; ++i) {
      for (int j = 0; j < 16; ++j) {
        double sum = 0.0;
        const int q = 32;
        for (int a = 0; a < q; ++a) {
          for (int b = 0; b < q; ++b) {
            const double tx = cam.tx_edge(j + (b + 0.5) / q), ty = cam.ty_edge(i + (a + 0.5) / q);
            const double mu = 1.0 / std::sqrt(1.0 + tx * tx + ty * ty);
            sum += p.exposure * ph.law(mu0, mu) / ph.law(mu0, 1.0);
          }
        }
        const double expect = sum / (q * q);
        worst_ref = std::max(worst_ref, std::abs(ref[static_cast<size_t>(i) * 16 + j] - expect));
        worst_fast = std::max(worst_fast, std::abs(fast[static_cast<size_t>(i) * 16 + j] - expect));
      }
    }
    EXPECT_LT(worst_ref, 2e-4) << law;
    EXPECT_LT(worst_fast, 1e-3) << law;
    if (law == "lambert") {
      EXPECT_NEAR(ref[0], ref[7 * 16 + 7], 1e-5);  // no limb brightening
    } else {
      EXPECT_GT(ref[0], ref[7 * 16 + 7]);
    }
  }
}

// A parabolic bowl z = -d (1 - r^2 / R^2) lit from +x at elevation e: along the centre
// line the floor is dark from the sun-side rim x = R down to x_s = R^2 tan(e) / d - R
// (the ray from x_s grazes the rim), so the shadow is 2 R - R^2 tan(e) / d long.
TEST(Photometry, CraterShadowLengthMatchesGeometry) {
  const double R = 50.0, d = 20.0, e_deg = 20.0, post = 0.5;
  HeightField f;
  f.cols = f.rows = 321;
  f.post_m = post;
  f.x0_m = f.y0_m = -80.0;
  f.z_m.resize(static_cast<size_t>(f.rows) * f.cols);
  for (int i = 0; i < f.rows; ++i) {
    for (int j = 0; j < f.cols; ++j) {
      const double x = f.x0_m + j * post, y = f.y0_m + i * post, r2 = x * x + y * y;
      f.z_m[f.index(i, j)] = static_cast<float>(-1000.0 - (r2 < R * R ? d * (1.0 - r2 / (R * R)) : 0.0));
    }
  }
  const auto t = std::make_shared<const Terrain>(std::move(f));
  CameraParams p;
  p.sun_elevation_deg = e_deg;
  p.sun_azimuth_deg = 0.0;
  p.reference_samples = 1;
  // A 256 x 256 reference image from straight above: pixel = 0.141 m at 500 m... use a
  // narrow line of sight instead: cast the shading directly along y = 0.
  const Photometry ph = Photometry::from(p);
  const double expected = 2.0 * R - R * R * std::tan(e_deg * M_PI / 180.0) / d;
  double dark = 0.0;
  const double dx = 0.05;
  for (double x = -R + dx / 2; x < R; x += dx) {
    const Vec3 o(x, 0.01, -900.0);
    const RayHit h = t->scene().intersect(o, -Vec3::UnitZ(), 0.0, 1e4);
    ASSERT_TRUE(h.hit);
    const Vec3 q = o - h.t_m * Vec3::UnitZ();
    const bool lit = h.normal.dot(ph.sun) > 0.0 && !t->scene().occluded(q + 0.02 * h.normal, ph.sun, 0.0, 1e4);
    dark += lit ? 0.0 : dx;
  }
  EXPECT_NEAR(dark, expected, 2.0 * post) << "expected " << expected << " m";
  // The fast path's radiance map sees the same shadow (cells along the centre line).
  const FastRenderer fr(std::make_shared<const RadianceMap>(t, ph, 1));
  double dark_cells = 0.0;
  for (double x = -R + post / 2; x < R; x += post) {
    double s0[4], s1[4], s2[4], s3[4];
    const double gx = (x + 80.0) / post, gy = 80.0 / post;
    fr.map().sat_at(gx - 0.5, gy - 0.5, s0);
    fr.map().sat_at(gx + 0.5, gy - 0.5, s1);
    fr.map().sat_at(gx - 0.5, gy + 0.5, s2);
    fr.map().sat_at(gx + 0.5, gy + 0.5, s3);
    const double l0 = s3[0] - s2[0] - s1[0] + s0[0];
    dark_cells += l0 < 0.05 * p.exposure ? post : 0.0;
  }
  EXPECT_NEAR(dark_cells, expected, 3.0 * post);
}

// The radiance map shares its rows out between threads; every cell depends only on the
// cell, so the SAT (every pyramid level) and the shadow count are the same bits for any
// thread count. A 1.2 x 0.8 km procedural patch with craters, boulders and albedo.
TEST(Photometry, RadianceMapIsBitIdenticalForAnyThreadCount) {
  TerrainParams tp;
  tp.crater_max_diameter_m = 300.0;
  const auto t =
      std::make_shared<const Terrain>(generate_lunar_terrain(tp, Extent{-600.0, 600.0, -400.0, 400.0}, -1000.0));
  CameraParams p;
  p.sun_elevation_deg = 12.0;  // long shadows
  const Photometry ph = Photometry::from(p);
  const RadianceMap one(t, ph, 1);
  EXPECT_GT(one.shadow_fraction(), 0.02);
  EXPECT_GT(one.sat_levels(), 4);
  for (int threads : {2, 3, 5}) {
    const RadianceMap many(t, ph, threads);
    EXPECT_EQ(many.shadow_fraction(), one.shadow_fraction()) << threads << " threads";
    ASSERT_EQ(many.sat_levels(), one.sat_levels());
    for (int l = 0; l < one.sat_levels(); ++l) {
      const auto& a = one.sat_texels(l);
      const auto& b = many.sat_texels(l);
      ASSERT_EQ(a.size(), b.size());
      size_t first = a.size();
      for (size_t k = 0; k < a.size() && first == a.size(); ++k) {
        if (std::memcmp(a[k].c, b[k].c, sizeof a[k].c) != 0) first = k;
      }
      EXPECT_EQ(first, a.size()) << threads << " threads, level " << l << ": first differing texel " << first;
    }
  }
}

// A coarse SAT level is the level-0 table subsampled: at block corners the box
// integrals agree to float rounding, and a box with fractional corners differs only
// through the blocks its edges cut.
TEST(Photometry, SatPyramidLevelsAreSubsampledLevelZero) {
  TerrainParams tp;
  tp.crater_max_diameter_m = 300.0;
  const auto t =
      std::make_shared<const Terrain>(generate_lunar_terrain(tp, Extent{-600.0, 600.0, -400.0, 400.0}, -1000.0));
  const RadianceMap m(t, Photometry::from(CameraParams{}), 1);
  for (int l = 1; l < m.sat_levels(); ++l) {
    const double step = static_cast<double>(1 << l);
    for (double gx : {0.0, step, 5.0 * step}) {
      for (double gy : {0.0, 2.0 * step, 3.0 * step}) {
        double a[4], b[4];
        m.sat_at(0, gx, gy, a);
        m.sat_at(l, gx, gy, b);
        for (int c = 0; c < 4; ++c)
          EXPECT_EQ(a[c], b[c]) << "level " << l << " at (" << gx << ", " << gy << ") channel " << c;
      }
    }
  }
}

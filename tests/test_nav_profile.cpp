#include "nav/nav_profile.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace pinpoint;

namespace {
nav::NavStep step(double alt, double fix_err_x, bool valid) {
  nav::NavStep s;
  s.true_alt_m = alt;
  s.r_true_m = Vec3(10.0, 20.0, alt - 1000.0);
  s.r_est_m = s.r_true_m + Vec3(3.0, 4.0, 0.0);
  s.v_true_mps = Vec3(1.0, 0.0, 0.0);
  s.v_est_mps = s.v_true_mps;
  s.P = nav::Mat6::Identity();
  s.fix.valid = valid;
  s.fix.xy_m = s.r_true_m.head<2>() + nav::Vec2(fix_err_x, 0.0);
  s.fix.cov_m2 = nav::Mat2::Identity() * 4.0;
  s.fix_accepted = valid;
  return s;
}
}  // namespace

TEST(NavProfile, BinsByAltitudeAndWritesTableCsvAndPng) {
  nav::NavProfile p(1000.0, 2000.0, 500.0, 16, 0.72);
  p.add(step(1100.0, 3.0, true));
  p.add(step(1200.0, 4.0, true));
  p.add(step(1300.0, 0.0, false));
  p.add(step(1700.0, 6.0, true));
  p.add(step(2500.0, 1.0, true));  // outside: ignored
  const auto b = p.bands();
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].steps, 3);
  EXPECT_EQ(b[0].fixes, 2);
  EXPECT_NEAR(b[0].fix_rms_m, std::sqrt((9.0 + 16.0) / 2.0), 1e-12);
  EXPECT_NEAR(b[0].fix_sigma_m, 2.0, 1e-12);
  EXPECT_NEAR(b[0].est_rms_m, 5.0, 1e-12);
  EXPECT_NEAR(b[0].nees, 25.0, 1e-9);
  EXPECT_NEAR(b[1].fix_rms_px, 6.0 / (0.72 * 1700.0 / 16), 1e-12);
  const std::string csv = nav::nav_profile_csv({p});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frame_px,alt_lo_m,alt_hi_m,steps,fixes,accepted,fix_rms_m,fix_sigma_m,fix_rms_px,est_rms_m,est_vel_rms_"
            "mps,nees");
  EXPECT_NE(nav::nav_profile_table({p}).find("| 16 px | 1000-1500 | 3 | 2 (2) |"), std::string::npos);
  const auto dir = std::filesystem::temp_directory_path() / ("pinpoint_nav_profile_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string png = (dir / "nav.png").string();
  nav::write_nav_profile_png(png, {p});
  std::ifstream in(png, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::filesystem::remove_all(dir);
}

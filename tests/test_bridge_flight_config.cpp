// bridge/flight_config: the flight configuration derived from the world's, and the
// mismatches the flight module cannot honour refused with both values named.
#include "bridge/flight_config.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <string>

#include "common/error.hpp"
#include "common/format.hpp"

using namespace pinpoint;

namespace {
std::string refusal(const Config& c) {
  try {
    (void)flight_config(c, "world.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// The world's defaults give exactly the flight module's defaults: the defaults of the two
// sides cannot drift apart unnoticed.
TEST(FlightConfig, TheDefaultWorldGivesTheFlightModulesDefaults) {
  const flight::FlightConfig c = flight_config(Config{});
  const flight::FlightConfig d;
  EXPECT_EQ(c.tmax_n, d.tmax_n);
  EXPECT_EQ(c.period_us, d.period_us);
  EXPECT_EQ(c.fallback_thrust_up_n, d.fallback_thrust_up_n);
  EXPECT_EQ(c.hold_steps, d.hold_steps);
  EXPECT_EQ(c.max_frame_age_us, d.max_frame_age_us);
}

TEST(FlightConfig, ThrustLimitAndHoverFallbackFollowTheVehicle) {
  Config w;
  w.vehicle.tmax_n = 3000.0;
  flight::FlightConfig c = flight_config(w);
  EXPECT_EQ(c.tmax_n, 3000.0f);
  EXPECT_EQ(c.fallback_thrust_up_n, static_cast<float>(1500.0 * 1.62));
  w.vehicle.tmax_n = 2000.0;  // cannot hover: the fallback is the whole thrust
  c = flight_config(w);
  EXPECT_EQ(c.fallback_thrust_up_n, 2000.0f);
  w.vehicle.wet_mass_kg = 1000.0;
  w.world.gravity_mps2 = 1.0;
  EXPECT_EQ(flight_config(w).fallback_thrust_up_n, 1000.0f);
}

TEST(FlightConfig, AnotherImageSizeIsRefusedNamingBothSizes) {
  Config w;
  w.camera.size = 32;
  const std::string m = refusal(w);
  EXPECT_NE(m.find("world.toml: camera.size = 32"), std::string::npos) << m;
  EXPECT_NE(m.find(std::to_string(flight::kImageSize) + " x " + std::to_string(flight::kImageSize)), std::string::npos)
      << m;
}

TEST(FlightConfig, AnotherGuidancePeriodIsRefusedNamingBothPeriods) {
  Config w;
  w.episode.dt_s = 0.1;
  const std::string m = refusal(w);
  EXPECT_NE(m.find("episode.dt_s = 0.1 s"), std::string::npos) << m;
  EXPECT_NE(m.find("0.2 s guidance period"), std::string::npos) << m;
  w.episode.dt_s = 0.2000001;  // rounds to the same microsecond count: accepted
  EXPECT_EQ(flight_config(w).period_us, flight::kGuidancePeriodUs);
}

TEST(FlightConfig, TheFlightComputerGetsEveryDerivedValue) {
  Config w;
  w.vehicle.tmax_n = 3000.0;
  const std::vector<std::string> a = flight_computer_args(flight_config(w), w.camera.size);
  const std::vector<std::string> expected = {"--tmax-n",
                                             "3000",
                                             "--fallback-n",
                                             "2430",
                                             "--period-us",
                                             "200000",
                                             "--image-size",
                                             std::to_string(flight::kImageSize),
                                             "--assurance",
                                             "0",
                                             "--monitor-mass-kg",
                                             "1500",
                                             "--monitor-ve-mps",
                                             format_double(static_cast<float>(225.0 * 9.80665)),
                                             "--monitor-gravity",
                                             format_double(1.62f),
                                             "--monitor-target-height-m",
                                             "1000",
                                             "--monitor-target-vz",
                                             "-1",
                                             "--monitor-dry-mass-kg",
                                             "1000",
                                             "--monitor-glide-tan",
                                             format_double(static_cast<float>(std::tan(10.0 * M_PI / 180.0))),
                                             "--monitor-glide-min-z-m",
                                             "20"};
  // The navigator's prior (the initial box's centre and uniform sigmas) and the map
  // matcher's parameters (the camera and the [nav] table).
  const auto f = [](double v) { return format_double(static_cast<float>(v)); };
  const double r12 = std::sqrt(12.0);
  const std::vector<std::string> navigation = {
      "--monitor-prior-x-m",          f(1750.0),      "--monitor-prior-y-m",          f(0.0),
      "--monitor-prior-z-m",          f(2350.0),      "--monitor-prior-x-sigma-m",    f(500.0 / r12),
      "--monitor-prior-y-sigma-m",    f(500.0 / r12), "--monitor-prior-z-sigma-m",    f(300.0 / r12),
      "--monitor-prior-vx-mps",       f(-90.0),       "--monitor-prior-vy-mps",       f(0.0),
      "--monitor-prior-vz-mps",       f(-25.0),       "--monitor-prior-vx-sigma-mps", f(20.0 / r12),
      "--monitor-prior-vy-sigma-mps", f(60.0 / r12),  "--monitor-prior-vz-sigma-mps", f(10.0 / r12),
      "--monitor-fix-gate",           f(13.8),        "--monitor-camera-k",           f(36.0 / 50.0),
      "--monitor-search-sigmas",      f(3.0),         "--monitor-min-peak",           f(0.5),
      "--monitor-min-contrast",       f(2e-3),        "--monitor-fix-sigma-scale",    f(4.0),
      "--monitor-fix-sigma-floor-px", f(0.1)};
  std::vector<std::string> all = expected;
  all.insert(all.end(), navigation.begin(), navigation.end());
  EXPECT_EQ(a, all);
}

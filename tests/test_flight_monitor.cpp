// The runtime assurance of flight/monitor.hpp: the navigator against closed-form
// kinematics, each of the monitor's tests tripping (and not tripping), the fallback's time
// to go against a plain double reference of the simulator's quartic, and the executive
// with the monitor on: the network's bits until the latch, the fallback's after.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

#include "flight_reference.hpp"
#include "generated/random_seed1.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/monitor.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace gen = pinpoint::flight::generated::random_seed1;

fl::MonitorConfig enabled() {
  fl::MonitorConfig m;
  m.enabled = true;
  return m;
}

// A navigator that knows its state (small covariance).
fl::Navigator known(float x, float y, float z, float vx, float vy, float vz) {
  fl::MonitorState s;
  fl::monitor_reset(s, enabled());
  const float r[3] = {x, y, z};
  const float v[3] = {vx, vy, vz};
  for (int i = 0; i < 3; ++i) s.nav.axis[i] = fl::NavAxis{r[i], v[i], 1.0f, 0.0f, 0.01f};
  s.nav.initialised = true;
  return s.nav;
}

TEST(FlightNavigator, ZeroThrustIsBallisticAndBurnsNothing) {
  const fl::MonitorConfig m = enabled();
  fl::Navigator n = known(100.0f, -50.0f, 2000.0f, -10.0f, 2.0f, -20.0f);
  const float zero[3] = {0.0f, 0.0f, 0.0f};
  for (int k = 0; k < 50; ++k) fl::nav_predict(n, zero, m, 0.2f);
  const float t = 10.0f;
  EXPECT_NEAR(n.axis[0].r, 100.0f - 10.0f * t, 1e-3f);
  EXPECT_NEAR(n.axis[1].v, 2.0f, 1e-5f);
  EXPECT_NEAR(n.axis[2].r, 2000.0f - 20.0f * t - 0.5f * m.gravity_mps2 * t * t, 1e-2f);
  EXPECT_NEAR(n.axis[2].v, -20.0f - m.gravity_mps2 * t, 1e-4f);
  EXPECT_EQ(n.mass_kg, m.wet_mass_kg);
  // The covariance grows (process noise), and stays symmetric positive.
  EXPECT_GT(n.axis[0].p00, 1.0f);
  EXPECT_GT(n.axis[0].p00 * n.axis[0].p11 - n.axis[0].p01 * n.axis[0].p01, 0.0f);
}

TEST(FlightNavigator, ThrustBurnsByTheRocketEquation) {
  const fl::MonitorConfig m = enabled();
  fl::Navigator n = known(0.0f, 0.0f, 1000.0f, 0.0f, 0.0f, 0.0f);
  const float thrust[3] = {3000.0f, 0.0f, 4000.0f};  // norm 5000 N
  fl::nav_predict(n, thrust, m, 0.2f);
  EXPECT_NEAR(n.mass_kg, m.wet_mass_kg - 5000.0f * 0.2f / m.exhaust_velocity_mps, 1e-3f);
  EXPECT_NEAR(n.axis[0].v, 3000.0f / m.wet_mass_kg * 0.2f, 1e-5f);
}

TEST(FlightNavigator, AnUnknownStateTakesItsFirstMeasurementWhole) {
  const fl::MonitorConfig m = enabled();
  fl::MonitorState s;
  fl::monitor_reset(s, m);
  EXPECT_FALSE(s.nav.initialised);
  fl::nav_update_altimeter(s.nav, 2400.0f, -25.0f, m);
  EXPECT_NEAR(s.nav.axis[2].r, 1400.0f, 0.5f);  // z = altitude - target height
  EXPECT_NEAR(s.nav.axis[2].v, -25.0f, 0.01f);
  const fl::StateEstimate e{{1800.0f, -120.0f, 1390.0f}, {-90.0f, 10.0f, -24.0f}};
  const float d2 = fl::nav_update_estimate(s.nav, e, m, true);
  EXPECT_LT(d2, 1.0f);
  EXPECT_TRUE(s.nav.initialised);
  EXPECT_NEAR(s.nav.axis[0].r, 1800.0f, 0.5f);
  EXPECT_NEAR(s.nav.axis[1].v, 10.0f, 0.05f);
}

// The fallback's time to go against the simulator's rule, written plainly in double:
// the smallest positive root of |g|^2 t^4 - 4 (v.v + v.vf + vf.vf) t^2
// + 24 (rf - r).(v + vf) t - 36 |rf - r|^2, by a fine scan.
double reference_tgo(const double r[3], const double v[3], double g, double vfz) {
  const double vf[3] = {0.0, 0.0, vfz};
  double dd = 0.0, vs = 0.0, dv = 0.0;
  for (int i = 0; i < 3; ++i) {
    dd += r[i] * r[i];
    vs += v[i] * v[i] + v[i] * vf[i] + vf[i] * vf[i];
    dv += -r[i] * (v[i] + vf[i]);
  }
  for (double t = 1e-3; t < 1e4; t += 1e-3) {
    if (g * g * t * t * t * t - 4.0 * vs * t * t + 24.0 * dv * t - 36.0 * dd > 0.0) return t;
  }
  return -1.0;
}

TEST(FlightFallback, TimeToGoIsTheSimulatorsQuarticRoot) {
  const fl::MonitorConfig m = enabled();
  const double states[][6] = {{1800, -120, 1400, -90, 10, -25},
                              {300, 20, 600, -20, 2, -30},
                              {5, -3, 40, -1, 0.5, -5},
                              {-50, 80, 1200, 5, -4, -40}};
  for (const auto& x : states) {
    const fl::Navigator n = known(static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2]),
                                  static_cast<float>(x[3]), static_cast<float>(x[4]), static_cast<float>(x[5]));
    const double ref = reference_tgo(x, x + 3, m.gravity_mps2, m.target_vz_mps);
    ASSERT_GT(ref, 0.0);
    EXPECT_NEAR(fl::fallback_time_to_go(n, m), ref, 2e-3 * ref + 2e-3) << x[2];
  }
}

TEST(FlightFallback, ThrustIsZemZevOnTheNavigatorAndWithinTmax) {
  const fl::MonitorConfig m = enabled();
  const fl::Navigator n = known(300.0f, 20.0f, 600.0f, -20.0f, 2.0f, -30.0f);
  const float tgo = fl::fallback_time_to_go(n, m);
  float t[3];
  fl::fallback_thrust(n, m, 6000.0f, t);
  const float r[3] = {300.0f, 20.0f, 600.0f};
  const float v[3] = {-20.0f, 2.0f, -30.0f};
  const float g[3] = {0.0f, 0.0f, -m.gravity_mps2};
  const float vf[3] = {0.0f, 0.0f, m.target_vz_mps};
  float norm2 = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const float zem = -(r[i] + v[i] * tgo + 0.5f * g[i] * tgo * tgo);
    const float zev = vf[i] - (v[i] + g[i] * tgo);
    const float a = 6.0f * zem / (tgo * tgo) - 2.0f * zev / tgo;
    norm2 += (m.wet_mass_kg * a) * (m.wet_mass_kg * a);
    EXPECT_NEAR(t[i], m.wet_mass_kg * a, 1e-2f) << i;
  }
  EXPECT_LE(t[0] * t[0] + t[1] * t[1] + t[2] * t[2], 6000.0f * 6000.0f);
  EXPECT_LT(norm2, 6000.0f * 6000.0f);  // this state is within Tmax: no saturation
}

// Told a vertical cap, the time to go grows until the vertical profile fits within it;
// a cap above what the profile needs changes nothing.
TEST(FlightFallback, CappedTimeToGoKeepsTheVerticalAxisWithinTheCap) {
  const fl::MonitorConfig m = enabled();
  // 20 m/s down at 2 km: the nominal profile brakes late, beyond half of Tmax.
  const fl::Navigator n = known(1200.0f, -80.0f, 2000.0f, -70.0f, 5.0f, -20.0f);
  const float root = fl::fallback_time_to_go(n, m);
  EXPECT_EQ(fl::fallback_capped_time_to_go(n, m, 6000.0f), root);
  const float cap = 0.5f * 6000.0f;
  const float tgo = fl::fallback_capped_time_to_go(n, m, cap);
  EXPECT_GT(tgo, root);
  float t[3];
  fl::fallback_thrust_for(n, m, tgo, 6000.0f, t);
  EXPECT_LE(t[2], m.fallback_cap_margin * cap * 1.0001f);
}

namespace {
// A point-mass descent (1 ms Euler steps, the vertical thrust capped at f Tmax) flown by
// the latched fallback on the true state; returns the speed at z = 0.
float fly_fallback(float f, std::uint32_t probe_steps, float* cap_found) {
  fl::MonitorConfig m = enabled();
  m.fallback_probe_steps = probe_steps;
  fl::MonitorState s;
  fl::monitor_reset(s, m);
  float r[3] = {1200.0f, -150.0f, 1800.0f};
  float v[3] = {-70.0f, 10.0f, -38.0f};
  float mass = 1450.0f;
  for (int k = 0; k < 2000 && r[2] > 0.0f; ++k) {
    for (int i = 0; i < 3; ++i) s.nav.axis[i] = fl::NavAxis{r[i], v[i], 1.0f, 0.0f, 0.01f};
    s.nav.mass_kg = mass;
    const fl::MonitorInputs in{false,   false,   true,    r[2] + m.target_height_m,         v[2], 6000.0f,
                               nullptr, nullptr, nullptr, static_cast<std::uint32_t>(k + 1)};
    float t[3];
    fl::fallback_step(s, m, in, 0.2f, t);
    t[2] = t[2] > f * 6000.0f ? f * 6000.0f : t[2];
    const float norm = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (int j = 0; j < 200 && r[2] > 0.0f; ++j) {
      for (int i = 0; i < 3; ++i) {
        v[i] += 0.001f * (t[i] / mass - (i == 2 ? m.gravity_mps2 : 0.0f));
        r[i] += 0.001f * v[i];
      }
      mass -= 0.001f * norm / m.exhaust_velocity_mps;
    }
  }
  *cap_found = s.fallback_cap_n;
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
}  // namespace

// The probe finds a vertical failure at f = 0.55 (and none without one) and the capped
// fallback lands it; blind to it, ZEM/ZEV brakes too late and hits the ground fast.
TEST(FlightFallback, TheProbeFindsAVerticalFailureAndTheCappedFallbackLandsIt) {
  float cap = -1.0f;
  const float blind = fly_fallback(0.55f, 0u, &cap);
  EXPECT_EQ(cap, 0.0f);
  EXPECT_GT(blind, 5.0f) << "blind ZEM/ZEV landed it: not a test of the probe";
  const float probed = fly_fallback(0.55f, 5u, &cap);
  EXPECT_NEAR(cap, 0.55f * 6000.0f, 0.03f * 6000.0f);
  EXPECT_LT(probed, 2.0f);
  EXPECT_LT(fly_fallback(1.0f, 5u, &cap), 2.0f);
  EXPECT_EQ(cap, 0.0f) << "a failure found where there is none";
}

// The monitor's inputs of one clean step at height z (above the target) descending at vz.
struct Feed {
  fl::MonitorState s;
  fl::MonitorConfig m = enabled();
  float pixels[fl::kImagePixels];
  std::uint32_t step = 0;
  Feed() {
    fl::monitor_reset(s, m);
    for (int i = 0; i < fl::kImagePixels; ++i) pixels[i] = 0.001f * static_cast<float>(i);
  }
  // Flies one step of a straight descent; returns whether the fallback flies.
  bool run(float z, float vz, const fl::StateEstimate* e, bool weights = false, bool new_frame = true) {
    if (new_frame) pixels[step % fl::kImagePixels] += 0.25f;
    ++step;
    const fl::MonitorInputs in{weights, false, true, z + m.target_height_m, vz, 6000.0f, pixels, pixels, e, step};
    const bool fallback = fl::monitor_step(s, m, in);
    const float hover[3] = {0.0f, 0.0f, m.wet_mass_kg * m.gravity_mps2};
    fl::nav_predict(s.nav, hover, m, 0.2f);
    return fallback;
  }
};

TEST(FlightMonitor, AConsistentReadOutNeverTrips) {
  Feed f;
  for (int k = 0; k < 300; ++k) {
    const float z = 2000.0f - 4.0f * static_cast<float>(k);  // -20 m/s, hover thrust
    const fl::StateEstimate e{{100.0f, 5.0f, z}, {0.0f, 0.0f, -20.0f}};
    ASSERT_FALSE(f.run(z, -20.0f, &e)) << k;
  }
  EXPECT_EQ(f.s.latched, 0u);
}

TEST(FlightMonitor, AReadOutThatJumpsTripsAfterSettlingAndLatching) {
  Feed f;
  int latched_at = -1;
  for (int k = 0; k < 200 && latched_at < 0; ++k) {
    const float z = 2000.0f - 4.0f * static_cast<float>(k);
    // From step 100 the network believes it is 600 m downrange of where it was.
    const float x = k >= 100 ? 700.0f : 100.0f;
    const fl::StateEstimate e{{x, 5.0f, z}, {0.0f, 0.0f, -20.0f}};
    if (f.run(z, -20.0f, &e)) latched_at = k;
  }
  ASSERT_GE(latched_at, 100);
  EXPECT_LE(latched_at, 100 + static_cast<int>(f.m.latch_steps));
  EXPECT_EQ(f.s.latched & fl::kMonConsistency, fl::kMonConsistency);
  EXPECT_EQ(f.s.switch_step, static_cast<std::uint32_t>(latched_at + 1));
  // The latched navigator shuts the jumped read-out out: it stays near x = 100.
  for (int k = 0; k < 20; ++k) {
    const fl::StateEstimate e{{700.0f, 5.0f, 1000.0f}, {0.0f, 0.0f, -20.0f}};
    f.run(1000.0f, -20.0f, &e);
  }
  EXPECT_LT(f.s.nav.axis[0].r, 200.0f);
}

TEST(FlightMonitor, NoReadOutIsTestedBeforeTheSettlingSteps) {
  Feed f;
  for (int k = 0; k + 1 < static_cast<int>(f.m.settle_steps); ++k) {
    const fl::StateEstimate e{{(k % 2) != 0 ? 900.0f : -900.0f, 0.0f, 1500.0f}, {0.0f, 0.0f, -20.0f}};
    ASSERT_FALSE(f.run(1500.0f, -20.0f, &e)) << k;
  }
}

TEST(FlightMonitor, AFrozenCameraTripsAfterItsSteps) {
  Feed f;
  const std::uint32_t trip = f.m.frozen_steps + f.m.latch_steps - 2;  // repeats to the latch
  f.run(1500.0f, -20.0f, nullptr);
  for (std::uint32_t k = 0; k + 1 < trip; ++k) ASSERT_FALSE(f.run(1500.0f, -20.0f, nullptr, false, false)) << k;
  EXPECT_TRUE(f.run(1500.0f, -20.0f, nullptr, false, false));
  EXPECT_EQ(f.s.latched, static_cast<std::uint32_t>(fl::kMonFrozen));
}

TEST(FlightMonitor, ClimbingTripsAndSoDoesADescentFullThrustCannotStop) {
  Feed climb;
  bool latched = false;
  for (int k = 0; k < 20 && !latched; ++k) latched = climb.run(1500.0f, 3.0f, nullptr);
  EXPECT_TRUE(latched);
  EXPECT_EQ(climb.s.latched, static_cast<std::uint32_t>(fl::kMonClimb));
  // 60 m/s at 300 m: stopping takes 60^2 / (2 (4 - 1.62)) = 756 m.
  Feed dive;
  latched = false;
  for (int k = 0; k < 5 && !latched; ++k) latched = dive.run(300.0f, -60.0f, nullptr);
  EXPECT_TRUE(latched);
  EXPECT_EQ(dive.s.latched, static_cast<std::uint32_t>(fl::kMonReach));
  // The same speed 900 m up can still be stopped.
  Feed high;
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(high.run(900.0f, -60.0f, nullptr));
}

// Without the map the stall test is off (the navigator's z carries the terrain's relief).
TEST(FlightMonitor, NoStallTestWithoutTheMap) {
  Feed hover;
  for (int j = 0; j < 200; ++j) EXPECT_FALSE(hover.run(50.0f, 0.0f, nullptr)) << j;
}

// The least time to rest at the target: from rest 2 sqrt(d / a); arriving at exactly
// the stopping speed u / a; too fast, brake through and come back; the sign of the
// offset does not matter.
TEST(FlightMonitor, ApproachAxisTimeIsTheBangBangMinimum) {
  EXPECT_NEAR(fl::approach_axis_time(50.0f, 0.0f, 2.0f), 2.0f * std::sqrt(25.0f), 1e-4f);
  EXPECT_NEAR(fl::approach_axis_time(-50.0f, 0.0f, 2.0f), 10.0f, 1e-4f);
  EXPECT_NEAR(fl::approach_axis_time(25.0f, -10.0f, 2.0f), 5.0f, 1e-4f);  // u^2 / 2a = d
  EXPECT_NEAR(fl::approach_axis_time(-25.0f, 10.0f, 2.0f), 5.0f, 1e-4f);
  // 20 m/s towards 25 m: stopping takes 100 m, 75 m past; back from rest: 2 sqrt(75/2).
  EXPECT_NEAR(fl::approach_axis_time(25.0f, -20.0f, 2.0f), 10.0f + 2.0f * std::sqrt(37.5f), 1e-3f);
  // Moving away: stop first, then come back.
  EXPECT_GT(fl::approach_axis_time(25.0f, 10.0f, 2.0f), fl::approach_axis_time(25.0f, 0.0f, 2.0f));
  EXPECT_EQ(fl::approach_axis_time(0.0f, 0.0f, 2.0f), 0.0f);
}

// The lost network's approach (the low-sun losses: 50-100 m off at 30-50 m, descending
// at 6-10 m/s) fails; a shallow approach that slows its descent and a small offset pass.
TEST(FlightMonitor, ApproachFailsOnlyWhenTheOffsetCannotBeFlownOut) {
  const fl::MonitorConfig m;
  auto nav = [](float x, float vx, float z, float vz) {
    fl::Navigator n{};
    n.axis[0] = fl::NavAxis{x, vx, 1.0f, 0.0f, 0.1f};
    n.axis[1] = fl::NavAxis{0.0f, 0.0f, 1.0f, 0.0f, 0.1f};
    n.axis[2] = fl::NavAxis{z, vz, 1.0f, 0.0f, 0.1f};
    n.mass_kg = 1400.0f;
    return n;
  };
  EXPECT_TRUE(fl::approach_violated(nav(80.0f, 0.0f, 40.0f, -8.0f), m));     // 10.3 s against 5 s
  EXPECT_FALSE(fl::approach_violated(nav(80.0f, 0.0f, 40.0f, -2.0f), m));    // 20 s to the ground
  EXPECT_FALSE(fl::approach_violated(nav(80.0f, -10.0f, 40.0f, -6.0f), m));  // on its way in
  EXPECT_FALSE(fl::approach_violated(nav(4.0f, 0.0f, 10.0f, -8.0f), m));     // within the offset floor
  EXPECT_FALSE(fl::approach_violated(nav(80.0f, 0.0f, 200.0f, -8.0f), m));   // above approach_max_z_m
  EXPECT_FALSE(fl::approach_violated(nav(80.0f, 0.0f, 40.0f, -1.0f), m));    // slower than the floor
  fl::MonitorConfig lax = m;
  lax.approach_ratio = 3.0f;
  EXPECT_FALSE(fl::approach_violated(nav(80.0f, 0.0f, 40.0f, -8.0f), lax));
}

// The glide slope: inside 1.5 x the 10 deg cone above 20 m fails; outside it, or below
// 20 m (where the cone is not meaningful), passes.
TEST(FlightMonitor, GlideFailsNearTheConeAboveItsFloor) {
  const fl::MonitorConfig m;
  auto nav = [](float x, float y, float z) {
    fl::Navigator n{};
    n.axis[0] = fl::NavAxis{x, 0.0f, 1.0f, 0.0f, 0.1f};
    n.axis[1] = fl::NavAxis{y, 0.0f, 1.0f, 0.0f, 0.1f};
    n.axis[2] = fl::NavAxis{z, -5.0f, 1.0f, 0.0f, 0.1f};
    n.mass_kg = 1400.0f;
    return n;
  };
  EXPECT_TRUE(fl::glide_violated(nav(300.0f, 200.0f, 80.0f), m));    // 80 < 1.5 x 0.176 x 361 = 95
  EXPECT_FALSE(fl::glide_violated(nav(300.0f, 200.0f, 110.0f), m));  // outside
  EXPECT_FALSE(fl::glide_violated(nav(300.0f, 200.0f, 15.0f), m));   // below the floor
  EXPECT_FALSE(fl::glide_violated(nav(0.0f, 0.0f, 500.0f), m));
}

// Fuel: 500 kg left stops 95 m/s easily; 20 kg does not (stopping 40 m/s at 1 050 kg
// takes 1 050 x (40 + 1.62 x 40 / 4.09) / 2206.5 = 26.5 kg).
TEST(FlightMonitor, FuelFailsWhenWhatIsLeftCannotStopTheVehicle) {
  const fl::MonitorConfig m;
  fl::Navigator n{};
  n.axis[0] = fl::NavAxis{0.0f, -90.0f, 1.0f, 0.0f, 0.1f};
  n.axis[2] = fl::NavAxis{2000.0f, -30.0f, 1.0f, 0.0f, 0.1f};
  n.mass_kg = 1500.0f;
  EXPECT_FALSE(fl::fuel_violated(n, m, 6000.0f));
  n.axis[0].v = 0.0f;
  n.axis[2].v = -40.0f;
  n.mass_kg = 1020.0f;
  EXPECT_TRUE(fl::fuel_violated(n, m, 6000.0f));
  n.mass_kg = 1050.0f;
  EXPECT_FALSE(fl::fuel_violated(n, m, 6000.0f));
}

TEST(FlightMonitor, AWeightFaultLatchesAtOnce) {
  Feed f;
  EXPECT_FALSE(f.run(1500.0f, -20.0f, nullptr));
  EXPECT_TRUE(f.run(1500.0f, -20.0f, nullptr, true));
  EXPECT_EQ(f.s.latched, static_cast<std::uint32_t>(fl::kMonWeights));
  EXPECT_EQ(f.s.switch_step, 2u);
}

TEST(FlightMonitor, ConfigValidRefusesEachBadField) {
  EXPECT_TRUE(fl::monitor_config_valid(fl::MonitorConfig{}));
  auto bad = [](auto edit) {
    fl::MonitorConfig m;
    edit(m);
    return !fl::monitor_config_valid(m);
  };
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.wet_mass_kg = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.gravity_mps2 = std::nanf(""); }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.target_vz_mps = 1.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.window_steps = fl::kMonitorMaxWindow + 1; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.window_steps = 0; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.frozen_steps = 1; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.latch_steps = 0; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.gate_chi2 = -1.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.est_pos_sigma_frac = -0.1f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.stall_steps = 0; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.stall_vz_mps = std::nanf(""); }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.trn.camera_k = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.trn.min_peak = 1.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.prior_r_sigma_m[1] = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.prior_v_mps[2] = std::nanf(""); }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.fix_gate_chi2 = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.map_alt_sigma_m = -1.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.approach_accel_mps2 = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.fallback_probe_steps = 51; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.glide_tan = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.dry_mass_kg = 1600.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.fuel_margin = std::nanf(""); }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.fallback_reveal_share = 1.5f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.fallback_cap_margin = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.approach_ratio = std::nanf(""); }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.approach_min_speed_mps = 0.0f; }));
  EXPECT_TRUE(bad([](fl::MonitorConfig& m) { m.approach_min_offset_m = -1.0f; }));
  fl::FlightConfig c;
  c.monitor.alt_sigma_m = 0.0f;
  EXPECT_FALSE(fl::config_valid(c));
}

// The executive with the monitor on flies the network's bits until the latch (a weight
// flip the scrub finds), then the fallback's, with kStatusAssured and the reason.
TEST(FlightExecutiveAssured, NetworkBitsUntilTheLatchThenTheFallback) {
  auto blob_on = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  auto blob_off = std::make_unique<fl::WeightBlobF32>(gen::kWeightsF32);
  auto on = std::make_unique<fl::GuidanceF32>();
  auto off = std::make_unique<fl::GuidanceF32>();
  fl::FlightConfig c_on;
  c_on.monitor.enabled = true;
  // The random network's read-out of random frames is nonsense: only the scrub may trip here.
  c_on.monitor.chi2_limit = 1.0e30f;
  c_on.monitor.gate_chi2 = 1.0e30f;
  ASSERT_EQ(fl::init(*on, c_on, *blob_on), fl::InitStatus::kOk);
  ASSERT_EQ(fl::init(*off, fl::FlightConfig{}, *blob_off), fl::InitStatus::kOk);
  fl::FlightCameraFrame frame{};
  flight_test::Rng rng(7);
  bool latched = false;
  for (int k = 0; k < 200 && !latched; ++k) {
    if (k == 20) reinterpret_cast<std::uint8_t*>(blob_on.get())[1000] ^= 0x10;  // an upset, monitored side
    if (k == 20) reinterpret_cast<std::uint8_t*>(blob_off.get())[1000] ^= 0x10;
    flight_test::random_image(rng, frame.pixels);
    const fl::TimeUs t = static_cast<fl::TimeUs>(k) * fl::kGuidancePeriodUs;
    frame.t_us = t - 15000;
    frame.sun_dir[2] = 1.0f;
    const fl::FlightAltimeterSample alt{2300.0f - 5.0f * static_cast<float>(k), -25.0f, true};
    const fl::StepOutput a = fl::step(*on, &frame, alt, t);
    const fl::StepOutput b = fl::step(*off, &frame, alt, t);
    latched = (a.status & fl::kStatusAssured) != 0u;
    if (!latched) {
      ASSERT_EQ(std::memcmp(a.thrust_n, b.thrust_n, sizeof a.thrust_n), 0) << k;
      ASSERT_EQ(a.status, b.status) << k;
      continue;
    }
    EXPECT_GE(k, 20) << a.assurance;
    EXPECT_EQ(a.assurance & fl::kMonWeights, fl::kMonWeights);
    EXPECT_NE(a.status & fl::kFaultWeights, 0u);
    EXPECT_NE(b.status & (fl::kStatusHold | fl::kStatusFallback), 0u);  // unmonitored: hold, then hover
    const float n2 = a.thrust_n[0] * a.thrust_n[0] + a.thrust_n[1] * a.thrust_n[1] + a.thrust_n[2] * a.thrust_n[2];
    EXPECT_LE(n2, on->config.tmax_n * on->config.tmax_n);
    EXPECT_NE(std::memcmp(a.thrust_n, b.thrust_n, sizeof a.thrust_n), 0);
  }
  EXPECT_TRUE(latched);
}

}  // namespace

// Every reason bit has its name, and the names are those episodes.csv records.
TEST(FlightMonitor, ReasonNamesCoverTheBits) {
  EXPECT_STREQ(fl::monitor_reason_name(0), "weights");
  EXPECT_STREQ(fl::monitor_reason_name(5), "reach");
  EXPECT_STREQ(fl::monitor_reason_name(6), "stall");
  EXPECT_STREQ(fl::monitor_reason_name(7), "approach");
  EXPECT_STREQ(fl::monitor_reason_name(9), "fuel");
  EXPECT_EQ(fl::monitor_reason_name(fl::kMonitorReasonCount), nullptr);
  EXPECT_EQ(1u << (fl::kMonitorReasonCount - 1), static_cast<unsigned>(fl::kMonFuel)) << "a bit without a name";
}

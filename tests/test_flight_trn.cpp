// The embedded map matcher (flight/trn.hpp) on a synthetic world: a smooth texture on
// flat ground, a frame rendered through the nadir pinhole by box-averaging each pixel's
// ground footprint. The fix recovers the camera's position from a wrong prediction; a
// texture-less map, a window off the map and a corrupted blob give no fix or are refused.
// (tests/test_trn_map.cpp holds the matcher to nav/ on the world's rendered frames.)
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "generated/random_seed1.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/trn.hpp"

namespace fl = pinpoint::flight;

namespace {

constexpr float kGroundZ = -1000.0f;
constexpr float kK = 0.72f;  // 36 mm sensor / 50 mm focal
constexpr int kSide = 128;   // pixels a side of each level (4 x 128^2 = the capacity)

// Twelve plane waves of wavelengths 180 m .. 1.6 km in scattered directions: texture at
// every level's scale and no period within the search.
double texture(double x, double y) {
  double v = 0.5;
  for (int i = 0; i < 12; ++i) {
    const double ang = 2.399963 * i;  // golden angle
    const double k = 2.0 * 3.141592653589793 / (180.0 * std::pow(1.22, i));
    v += 0.035 * std::sin(k * (std::cos(ang) * x + std::sin(ang) * y) + 1.7 * i);
  }
  return v;
}

// Box mean of the texture over [x0, x0 + s) x [y0, y0 + s), 6 x 6 samples.
double box_mean(double x0, double y0, double s) {
  double sum = 0.0;
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 6; ++i) sum += texture(x0 + (i + 0.5) * s / 6.0, y0 + (j + 0.5) * s / 6.0);
  }
  return sum / 36.0;
}

std::unique_ptr<fl::TrnMapBlob> make_map(bool flat = false) {
  auto m = std::make_unique<fl::TrnMapBlob>();
  m->magic = fl::kTrnMapMagic;
  m->version = fl::kTrnMapVersion;
  m->levels = 4;
  for (int l = 0; l < 4; ++l) {
    fl::TrnMapLevel& lv = m->level[l];
    lv.res_m = 16.0f * static_cast<float>(1 << l);
    lv.x0_m = -0.5f * kSide * lv.res_m;
    lv.y0_m = -0.5f * kSide * lv.res_m;
    lv.cols = lv.rows = kSide;
    lv.offset = static_cast<std::uint32_t>(l * kSide * kSide);
    lv.height_base_m = kGroundZ;
    lv.height_step_m = 1.0f;
    for (int p = 0; p < kSide; ++p) {
      for (int q = 0; q < kSide; ++q) {
        const double v = flat ? 0.5 : box_mean(lv.x0_m + q * lv.res_m, lv.y0_m + p * lv.res_m, lv.res_m);
        m->radiance[lv.offset + p * kSide + q] = static_cast<std::uint8_t>(std::lround(255.0 * v));
        m->height[lv.offset + p * kSide + q] = 0;
      }
    }
  }
  m->crc = fl::trn_map_crc(*m);
  return m;
}

// The frame of a nadir camera at (x, y, z) over the flat ground: pixel (row r, column c)
// sees [x + (c - N/2) s, ...) x [y + (N/2 - r - 1) s, ...), s = k h / N.
void render(float x, float y, float z, float* pixels) {
  const int n = fl::kImageSize;
  const double s = kK * (z - kGroundZ) / n;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      pixels[r * n + c] = static_cast<float>(box_mean(x + (c - 0.5 * n) * s, y + (0.5 * n - r - 1) * s, s));
    }
  }
}

fl::TrnConfig config() {
  fl::TrnConfig c;
  c.camera_k = kK;
  return c;
}

}  // namespace

TEST(FlightTrn, MapChecksRefuseCorruption) {
  auto m = make_map();
  EXPECT_EQ(fl::trn_map_valid(*m), fl::TrnMapStatus::kOk);
  m->radiance[1234] ^= 0x10;
  EXPECT_EQ(fl::trn_map_valid(*m), fl::TrnMapStatus::kCrc);
  m->radiance[1234] ^= 0x10;
  m->version = 2;
  EXPECT_EQ(fl::trn_map_valid(*m), fl::TrnMapStatus::kVersion);
  m->version = fl::kTrnMapVersion;
  m->level[2].res_m = 60.0f;
  EXPECT_EQ(fl::trn_map_valid(*m), fl::TrnMapStatus::kGeometry);
  m->level[2].res_m = 64.0f;
  m->level[3].offset = fl::kTrnMapCapacity - 100;
  EXPECT_EQ(fl::trn_map_valid(*m), fl::TrnMapStatus::kCapacity);
}

TEST(FlightTrn, GroundHeightIsTheLevelsBilinearHeight) {
  auto m = make_map();
  EXPECT_FLOAT_EQ(fl::trn_ground_z(*m, 0, 10.0f, -20.0f), kGroundZ);
  m->height[m->level[1].offset + 64 * kSide + 64] = 100;  // pixel centre (16, 16) m on level 1 (32 m)
  EXPECT_NEAR(fl::trn_ground_z(*m, 1, 16.0f, 16.0f), kGroundZ + 100.0f, 1e-3f);
  EXPECT_NEAR(fl::trn_ground_z(*m, 1, 32.0f, 16.0f), kGroundZ + 50.0f, 1e-3f);
  EXPECT_EQ(fl::trn_coarse_level(*m, 0.0f, 0.0f), 3);
  EXPECT_EQ(fl::trn_coarse_level(*m, 1.0e5f, 0.0f), -1);
}

// From a prediction 60 m and 45 m off, at heights from 3.4 km down to 1.1 km, the fix
// lands within a fifth of the matched level's pixel of the truth, and its stated sigma
// covers the error.
TEST(FlightTrn, LocatesTheFrameFromAWrongPrediction) {
  auto m = make_map();
  auto s = std::make_unique<fl::TrnScratch>();
  const fl::TrnConfig c = config();
  float pixels[fl::kImagePixels];
  const float heights[] = {3400.0f, 2500.0f, 1800.0f, 1100.0f};
  for (const float h : heights) {
    const float x = 310.0f, y = -140.0f, z = kGroundZ + h;
    render(x, y, z, pixels);
    const fl::TrnFix f = fl::trn_locate(*m, c, pixels, x + 60.0f, y - 45.0f, 50.0f * 50.0f, 50.0f * 50.0f, z, *s);
    ASSERT_TRUE(f.valid) << "h " << h << " reason " << f.reason;
    const float res = m->level[f.level].res_m;
    EXPECT_LT(std::hypot(f.x_m - x, f.y_m - y), 0.2f * res) << "h " << h << " level " << f.level;
    EXPECT_GT(f.peak, 0.8f);
    EXPECT_LT(std::fabs(f.x_m - x), 4.0f * std::sqrt(f.cov_xx) + 0.5f);
    EXPECT_LT(std::fabs(f.y_m - y), 4.0f * std::sqrt(f.cov_yy) + 0.5f);
    EXPECT_GT(f.cov_xx * f.cov_yy - f.cov_xy * f.cov_xy, 0.0f);
  }
}

TEST(FlightTrn, NoFixWithoutTextureOrOffTheMap) {
  auto flat = make_map(true);
  auto m = make_map();
  auto s = std::make_unique<fl::TrnScratch>();
  float pixels[fl::kImagePixels];
  render(0.0f, 0.0f, kGroundZ + 2000.0f, pixels);
  const fl::TrnFix a = fl::trn_locate(*flat, config(), pixels, 0.0f, 0.0f, 400.0f, 400.0f, kGroundZ + 2000.0f, *s);
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.reason, fl::kTrnFlatMap);
  const fl::TrnFix b = fl::trn_locate(*m, config(), pixels, 9000.0f, 0.0f, 400.0f, 400.0f, kGroundZ + 2000.0f, *s);
  EXPECT_FALSE(b.valid);
  EXPECT_EQ(b.reason, fl::kTrnNoLevel);
  // A prediction too uncertain for every level's window.
  const fl::TrnFix c = fl::trn_locate(*m, config(), pixels, 0.0f, 0.0f, 1.0e8f, 1.0e8f, kGroundZ + 2000.0f, *s);
  EXPECT_EQ(c.reason, fl::kTrnNoLevel);
  for (float& p : pixels) p = 0.4f;
  const fl::TrnFix d = fl::trn_locate(*m, config(), pixels, 0.0f, 0.0f, 400.0f, 400.0f, kGroundZ + 2000.0f, *s);
  EXPECT_EQ(d.reason, fl::kTrnFlatFrame);
}

namespace {
// A descent over the synthetic map flown by a constant command on the nominal vehicle
// (what the navigator models), the camera and altimeter sampling the truth.
struct Truth {
  float r[3], v[3], mass;
};
void fly_step(Truth& t, const float thrust[3], const fl::MonitorConfig& m, float dt) {
  for (int i = 0; i < 3; ++i) {
    const float acc = thrust[i] / t.mass - (i == 2 ? m.gravity_mps2 : 0.0f);
    t.r[i] += t.v[i] * dt + 0.5f * acc * dt * dt;
    t.v[i] += acc * dt;
  }
  t.mass = fl::burnt_mass(t.mass, thrust, dt, m.exhaust_velocity_mps, m.wet_mass_kg);
}
}  // namespace

// The monitor's navigator with the map: from a prior 150 m off, the fixes bring its
// horizontal error under 5 m within 10 s; the altimeter over the map's ground gives z.
TEST(FlightTrn, NavigatorConvergesFromThePrior) {
  auto map = make_map();
  fl::MonitorConfig m;
  m.target_height_m = -kGroundZ;
  m.trn = config();
  m.prior_r_m[0] = 420.0f;
  m.prior_r_m[1] = -290.0f;
  m.prior_r_m[2] = 1500.0f;
  m.prior_v_mps[0] = -10.0f;
  m.prior_v_mps[1] = 5.0f;
  m.prior_v_mps[2] = -20.0f;
  m.prior_r_sigma_m[0] = m.prior_r_sigma_m[1] = 150.0f;
  auto s = std::make_unique<fl::MonitorState>();
  fl::monitor_reset(*s, m, map.get());
  Truth t{{300.0f, -200.0f, 1500.0f}, {-12.0f, 4.0f, -20.0f}, m.wet_mass_kg};
  const float thrust[3] = {300.0f, -200.0f, 2600.0f};
  float pixels[fl::kImagePixels];
  std::uint32_t fused = 0;
  for (std::uint32_t k = 1; k <= 50; ++k) {
    render(t.r[0], t.r[1], t.r[2], pixels);
    const fl::MonitorInputs in{false,  false,   true, t.r[2] + m.target_height_m, t.v[2], 6000.0f, pixels,
                               pixels, nullptr, k};
    (void)fl::monitor_step(*s, m, in);
    fused = s->fixes_fused;
    fl::nav_predict(s->nav, thrust, m, 0.2f);
    fly_step(t, thrust, m, 0.2f);
  }
  EXPECT_GT(fused, 40u);
  EXPECT_LT(std::hypot(s->nav.axis[0].r - t.r[0], s->nav.axis[1].r - t.r[1]), 5.0f);
  EXPECT_LT(std::fabs(s->nav.axis[2].r - t.r[2]), 5.0f);
  EXPECT_LT(std::hypot(s->nav.axis[0].v - t.v[0], s->nav.axis[1].v - t.v[1]), 1.0f);
}

// init() refuses a map without the monitor or a corrupted one; a byte of the map changed
// after init() is found by the map scrub, which stops the navigator's use of the map.
TEST(FlightTrn, ExecutiveChecksAndScrubsTheMap) {
  auto map = make_map();
  auto g = std::make_unique<fl::GuidanceF32>();
  fl::FlightConfig c;
  EXPECT_EQ(fl::init(*g, c, pinpoint::flight::generated::random_seed1::kWeightsF32, map.get()), fl::InitStatus::kMap);
  c.monitor.enabled = true;
  map->height[77] ^= 1;
  EXPECT_EQ(fl::init(*g, c, pinpoint::flight::generated::random_seed1::kWeightsF32, map.get()), fl::InitStatus::kMap);
  map->height[77] ^= 1;
  ASSERT_EQ(fl::init(*g, c, pinpoint::flight::generated::random_seed1::kWeightsF32, map.get()), fl::InitStatus::kOk);
  EXPECT_EQ(g->monitor.map, map.get());
  map->radiance[40000] ^= 0x80;  // a single-event upset in the map's memory
  fl::FlightCameraFrame f{};
  f.sun_dir[2] = 1.0f;
  render(0.0f, 0.0f, 1500.0f, f.pixels);
  const fl::FlightAltimeterSample alt{2500.0f, -20.0f, true};
  const int pass_steps = static_cast<int>(sizeof(fl::TrnMapBlob) / c.scrub_bytes_per_step) + 2;
  std::uint32_t status = 0;
  int k = 0;
  for (; k < 2 * pass_steps && (status & fl::kStatusMapFault) == 0u; ++k) {
    f.t_us = static_cast<fl::TimeUs>(k) * 200000;
    status = fl::step(*g, &f, alt, f.t_us).status;
  }
  EXPECT_NE(status & fl::kStatusMapFault, 0u);
  EXPECT_LE(k, pass_steps);
  EXPECT_EQ(g->monitor.map, nullptr);
  fl::reset(*g);
  EXPECT_EQ(g->monitor.map, nullptr) << "latched until the next init()";
  map->radiance[40000] ^= 0x80;
  ASSERT_EQ(fl::init(*g, c, pinpoint::flight::generated::random_seed1::kWeightsF32, map.get()), fl::InitStatus::kOk);
  EXPECT_EQ(g->monitor.map, map.get());
}

// A frozen camera (the same pixels, the clock running on) gives one fix, not a fix per
// step pinned to the past.
TEST(FlightTrn, NavigatorDoesNotMatchARepeatedFrame) {
  auto map = make_map();
  fl::MonitorConfig m;
  m.target_height_m = -kGroundZ;
  m.trn = config();
  m.prior_r_m[0] = 0.0f;
  m.prior_r_m[1] = 0.0f;
  m.prior_r_m[2] = 1500.0f;
  m.prior_v_mps[0] = m.prior_v_mps[1] = m.prior_v_mps[2] = 0.0f;
  auto s = std::make_unique<fl::MonitorState>();
  fl::monitor_reset(*s, m, map.get());
  float pixels[fl::kImagePixels];
  render(10.0f, -20.0f, 1500.0f, pixels);
  for (std::uint32_t k = 1; k <= 5; ++k) {
    const fl::MonitorInputs in{false, false, true, 2500.0f, 0.0f, 6000.0f, pixels, pixels, nullptr, k};
    (void)fl::monitor_step(*s, m, in);
  }
  EXPECT_EQ(s->fixes_fused, 1u);
  EXPECT_EQ(s->last_fix.reason, fl::kTrnRepeatedFrame);
}

// With the map, a descent that stops above the target (a network that lost the ground
// hovers until the fuel is gone) trips after stall_steps; a slow descent and the last
// metre do not.
TEST(FlightTrn, AStalledDescentAboveTheTargetTrips) {
  auto map = make_map();
  fl::MonitorConfig m;
  m.target_height_m = -kGroundZ;
  m.trn = config();
  m.prior_r_m[0] = m.prior_r_m[1] = 0.0f;
  m.prior_v_mps[0] = m.prior_v_mps[1] = m.prior_v_mps[2] = 0.0f;
  float pixels[fl::kImagePixels];
  render(5.0f, -5.0f, 50.0f, pixels);
  // z above the target, vz; returns the step (from 1) that latched, 0 for none in 200.
  auto fly = [&](float z, float vz) {
    auto s = std::make_unique<fl::MonitorState>();
    m.prior_r_m[2] = z;
    fl::monitor_reset(*s, m, map.get());
    for (std::uint32_t k = 1; k <= 200; ++k) {
      pixels[0] = 0.001f * static_cast<float>(k);  // a new frame each step
      const fl::MonitorInputs in{false, false, true, z + m.target_height_m, vz, 6000.0f, pixels, pixels, nullptr, k};
      if (fl::monitor_step(*s, m, in)) {
        EXPECT_EQ(s->latched, static_cast<std::uint32_t>(fl::kMonStall));
        return k;
      }
    }
    return 0u;
  };
  EXPECT_EQ(fly(50.0f, 0.0f), m.stall_steps + m.latch_steps - 1);
  EXPECT_EQ(fly(50.0f, -1.0f), 0u);
  EXPECT_EQ(fly(0.5f, 0.0f), 0u);
}

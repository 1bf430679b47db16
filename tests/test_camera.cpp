#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "sim/altimeter.hpp"
#include "sim/camera/camera_sensor.hpp"
#include "sim/camera/image_io.hpp"
#include "sim/camera/renderer.hpp"
#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/terrain/procedural.hpp"
#include "sim/zemzev.hpp"

using namespace pinpoint;

namespace {

// The default configuration's terrain, built once for the whole test program.
struct World {
  Config config;
  std::shared_ptr<const Terrain> terrain;
  std::shared_ptr<const Renderer> fast, reference, reference_fine;
};
const World& world() {
  static const World w = [] {
    World x;
    const auto t0 = std::chrono::steady_clock::now();
    x.terrain = make_terrain(x.config);
    x.fast = make_renderer("fast", x.terrain, x.config.camera);
    CameraParams rp = x.config.camera;
    rp.reference_samples = 6;
    x.reference = make_renderer("reference", x.terrain, rp);
    rp.reference_samples = 16;  // a 16x16 pixel spans ~75 x 75 cells: 256 samples keep its noise < 1 %
    x.reference_fine = make_renderer("reference", x.terrain, rp);
    std::printf("default terrain + radiance map: %.2f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return x;
  }();
  return w;
}

std::vector<Vec3> descent_positions(const Config& c, int every) {
  Environment env(c, flat_surface(c), default_sensors(c));
  ZemZevGuidance g(zemzev_params(c));
  const Scenario s = sample_scenarios(c, 7, 1)[0];
  std::vector<TrajectoryRow> rows;
  fly_episode(env, g, s, 1, &rows);
  std::vector<Vec3> out;
  for (size_t k = 0; k < rows.size(); k += static_cast<size_t>(every)) out.push_back(rows[k].r_m);
  out.push_back(rows.back().r_m);
  return out;
}

struct Agreement {
  double rms_raw = 0.0;   // RMS of fast - reference, [0, 1] frames
  double rms_norm = 0.0;  // RMS of the standardised frames, over the reference's range
  double worst_frame_raw = 0.0;
};

Agreement compare_along_descent(int size, int every, const Renderer& reference) {
  const World& w = world();
  const PinholeCamera cam{size, w.config.camera.focal_mm, w.config.camera.sensor_mm};
  Agreement a;
  std::vector<float> f, r, fs(static_cast<size_t>(size) * size), rs(fs.size());
  double sum_raw = 0.0, sum_norm = 0.0;
  size_t n = 0;
  for (const Vec3& p : descent_positions(w.config, every)) {
    w.fast->render(p, cam, f);
    reference.render(p, cam, r);
    standardise_frame(f.data(), size * size, fs.data());
    standardise_frame(r.data(), size * size, rs.data());
    const auto [lo, hi] = std::minmax_element(rs.begin(), rs.end());
    const double range = std::max(1e-6, static_cast<double>(*hi - *lo));
    double frame_raw = 0.0;
    for (size_t k = 0; k < f.size(); ++k) {
      frame_raw += (f[k] - r[k]) * (f[k] - r[k]);
      sum_norm += (fs[k] - rs[k]) * (fs[k] - rs[k]) / (range * range);
    }
    sum_raw += frame_raw;
    a.worst_frame_raw = std::max(a.worst_frame_raw, std::sqrt(frame_raw / f.size()));
    n += f.size();
  }
  a.rms_raw = std::sqrt(sum_raw / n);
  a.rms_norm = std::sqrt(sum_norm / n);
  return a;
}

}  // namespace

TEST(Pinhole, FieldOfViewAndFootprint) {
  const PinholeCamera cam{16, 50.0, 36.0};
  EXPECT_NEAR(cam.fov_rad() * 180.0 / M_PI, 39.598, 1e-3);
  EXPECT_DOUBLE_EQ(cam.tx_edge(0), -0.36);
  EXPECT_DOUBLE_EQ(cam.tx_edge(16), 0.36);
  EXPECT_DOUBLE_EQ(cam.ty_edge(0), 0.36);  // row 0 = top = +y
  // 2500 m above the ground one pixel covers 2500 * 0.72 / 16 = 112.5 m.
  EXPECT_DOUBLE_EQ((cam.tx_edge(1) - cam.tx_edge(0)) * 2500.0, 112.5);
}

TEST(Camera, ImageOrientationFollowsTheFrameConvention) {
  // Flat ground, bright albedo in the +x, +y quadrant: the image's top right.
  HeightField f;
  f.cols = f.rows = 301;
  f.post_m = 2.0;
  f.x0_m = f.y0_m = -300.0;
  f.z_m.assign(static_cast<size_t>(301 * 301), -1000.0f);
  f.albedo.assign(f.z_m.size(), 1.0f);
  for (int i = 151; i < 301; ++i)
    for (int j = 151; j < 301; ++j) f.albedo[f.index(i, j)] = 1.5f;
  const auto t = std::make_shared<const Terrain>(std::move(f));
  const CameraParams p;
  for (const char* kind : {"fast", "reference"}) {
    std::vector<float> img;
    make_renderer(kind, t, p, nullptr, 1)->render(Vec3(0, 0, -500), PinholeCamera{8, 50, 36}, img);
    EXPECT_GT(img[0 * 8 + 7], 1.3f * img[0 * 8 + 0]) << kind;  // top right vs top left
    EXPECT_GT(img[0 * 8 + 7], 1.3f * img[7 * 8 + 7]) << kind;  // top right vs bottom right
  }
}

TEST(Camera, RepeatedRendersGiveIdenticalBits) {
  const World& w = world();
  const Vec3 r(1800.0, 120.0, 2300.0);
  for (const auto& ren : {w.fast, w.reference}) {
    std::vector<float> a, b;
    ren->render(r, PinholeCamera{16, 50, 36}, a);
    ren->render(r, PinholeCamera{16, 50, 36}, b);
    EXPECT_EQ(a, b) << ren->name();
    float lo = 1, hi = 0;
    for (float v : a) lo = std::min(lo, v), hi = std::max(hi, v);
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f);
    EXPECT_GT(hi - lo, 0.05f) << ren->name() << ": a featureless frame";
  }
}

TEST(Camera, FootprintOffTheTerrainIsAClearError) {
  const World& w = world();
  std::vector<float> img;
  for (const auto& ren : {w.fast, w.reference}) {
    try {
      ren->render(Vec3(9000.0, 0.0, 2300.0), PinholeCamera{16, 50, 36}, img);
      ADD_FAILURE() << ren->name() << ": no error";
    } catch (const OutOfTerrainError& e) {
      EXPECT_NE(std::string(e.what()).find("outside the terrain"), std::string::npos) << e.what();
    }
  }
}

TEST(Camera, FastMatchesReferenceAlongADescent16) {
  const Agreement a = compare_along_descent(16, 8, *world().reference_fine);
  std::printf("16x16: RMS fast-reference %.4f (raw [0,1]), %.4f (standardised / range), worst frame %.4f\n", a.rms_raw,
              a.rms_norm, a.worst_frame_raw);
  EXPECT_LE(a.rms_raw, 0.02);
  EXPECT_LE(a.rms_norm, 0.02);
}

TEST(Camera, FastMatchesReferenceAlongADescent64) {
  const Agreement a = compare_along_descent(64, 24, *world().reference);
  std::printf("64x64: RMS fast-reference %.4f (raw [0,1]), %.4f (standardised / range), worst frame %.4f\n", a.rms_raw,
              a.rms_norm, a.worst_frame_raw);
  EXPECT_LE(a.rms_raw, 0.02);
  EXPECT_LE(a.rms_norm, 0.02);
}

// The fast path reads a coarse SAT level when pixels span many cells (blocks cut by a
// box's edge taken as uniform); against the exact level 0 along the descent the
// difference stays far below the fast-vs-reference residual.
TEST(Camera, SatPyramidAddsLittleErrorAlongADescent) {
  const World& w = world();
  const auto& fast = dynamic_cast<const FastRenderer&>(*w.fast);
  const FastRenderer exact(std::shared_ptr<const RadianceMap>(w.fast, &fast.map()), 1e9);  // same map, level 0 only
  for (int size : {16, 64}) {
    const PinholeCamera cam{size, w.config.camera.focal_mm, w.config.camera.sensor_mm};
    std::vector<float> a, b;
    double sum = 0.0, worst = 0.0;
    size_t n = 0;
    for (const Vec3& p : descent_positions(w.config, 8)) {
      fast.render(p, cam, a);
      exact.render(p, cam, b);
      for (size_t k = 0; k < a.size(); ++k) {
        sum += (a[k] - b[k]) * (a[k] - b[k]);
        worst = std::max(worst, static_cast<double>(std::abs(a[k] - b[k])));
      }
      n += a.size();
    }
    const double rms = std::sqrt(sum / n);
    std::printf("%dx%d: RMS SAT pyramid - exact level 0 %.5f, worst pixel %.4f\n", size, size, rms, worst);
    EXPECT_LE(rms, 0.002) << size;
  }
}

TEST(CameraSensor, EpisodesCarryDeterministicFramesWithoutReallocation) {
  const World& w = world();
  Config c = w.config;
  c.camera.noise_sigma = 0.01;
  auto make = [&] {
    std::vector<std::unique_ptr<Sensor>> s;
    s.push_back(std::make_unique<RadarAltimeter>(c.altimeter));
    s.push_back(std::make_unique<CameraSensor>(w.fast, c.camera));
    return std::make_unique<Environment>(c, w.terrain, std::move(s));
  };
  auto e1 = make(), e2 = make();
  const Scenario s = sample_scenarios(c, 3, 1)[0];
  e1->reset(s, 11);
  e2->reset(s, 11);
  const float* data = e1->observation().camera.pixels.data();
  ZemZevGuidance g1(zemzev_params(c)), g2(zemzev_params(c));
  int steps = 0;
  while (!e1->done() && steps < 60) {
    const Observation& o1 = e1->observation();
    const Observation& o2 = e2->observation();
    ASSERT_EQ(o1.camera.size, 16);
    ASSERT_EQ(o1.camera.pixels, o2.camera.pixels) << "step " << steps;
    ASSERT_EQ(o1.camera.pixels.data(), data);
    EXPECT_DOUBLE_EQ(o1.camera.t_s, o1.t_s);
    EXPECT_NEAR(o1.altimeter.altitude_m, o1.truth.r_m.z() - w.terrain->ground_z_m(o1.truth.r_m.x(), o1.truth.r_m.y()),
                1e-9);
    e1->step(g1.command_n(o1));
    e2->step(g2.command_n(o2));
    ++steps;
  }
  EXPECT_EQ(steps, 60);
}

// ---- the operating envelope ---------------------------------------------------------

namespace {
// Frames of the first `steps` guidance steps of one episode under `c`, the camera made
// from `suns` (one node: the fast renderer at the nominal sun).
std::vector<std::vector<float>> envelope_frames(const Config& c, std::vector<SunNode> suns, uint64_t noise_seed,
                                                int steps, CameraConditions* cond = nullptr) {
  const World& w = world();
  std::vector<std::unique_ptr<Sensor>> s;
  s.push_back(std::make_unique<RadarAltimeter>(c.altimeter, c.envelope));
  auto cam = std::make_unique<CameraSensor>(std::move(suns), c.camera, c.envelope);
  const CameraSensor* cam_ptr = cam.get();
  s.push_back(std::move(cam));
  Environment env(c, w.terrain, std::move(s));
  env.reset(sample_scenarios(c, 3, 1)[0], noise_seed);
  if (cond) *cond = cam_ptr->conditions();
  ZemZevGuidance g(zemzev_params(c));
  std::vector<std::vector<float>> out;
  for (int k = 0; k < steps && !env.done(); ++k) {
    out.push_back(env.observation().camera.pixels);
    env.step(g.command_n(env.observation()));
  }
  return out;
}
std::vector<SunNode> nominal_sun(const Config& c) {
  return {SunNode{c.camera.sun_elevation_deg, c.camera.sun_azimuth_deg, world().fast}};
}
}  // namespace

TEST(CameraEnvelope, NominalEnvelopeDrawsNothingAndGivesTheSameFrames) {
  // The default envelope is off: the frames (and the noise stream behind them) are those
  // of the plain sensor, bit for bit.
  Config c = world().config;
  c.camera.noise_sigma = 0.01;
  const auto plain = [&] {
    std::vector<std::unique_ptr<Sensor>> s;
    s.push_back(std::make_unique<RadarAltimeter>(c.altimeter));
    s.push_back(std::make_unique<CameraSensor>(world().fast, c.camera));
    Environment env(c, world().terrain, std::move(s));
    env.reset(sample_scenarios(c, 3, 1)[0], 5);
    return env.observation().camera.pixels;
  }();
  const auto frames = envelope_frames(c, nominal_sun(c), 5, 1);
  EXPECT_EQ(frames.at(0), plain);
}

TEST(CameraEnvelope, GainScalesEveryPixelAndIsDrawnPerEpisode) {
  Config c = world().config;
  c.envelope.gain_spread = 0.2;
  CameraConditions cond;
  const auto frames = envelope_frames(c, nominal_sun(c), 9, 1, &cond);
  Config nominal = world().config;
  const auto ref = envelope_frames(nominal, nominal_sun(nominal), 9, 1);
  EXPECT_GE(cond.gain, 0.8);
  EXPECT_LE(cond.gain, 1.2);
  EXPECT_NE(cond.gain, 1.0);
  for (size_t i = 0; i < ref[0].size(); ++i) {
    EXPECT_FLOAT_EQ(frames[0][i], static_cast<float>(std::min(1.0, ref[0][i] * cond.gain))) << i;
  }
  // Another episode seed draws another gain; the same seed the same one.
  CameraConditions other, again;
  envelope_frames(c, nominal_sun(c), 10, 1, &other);
  envelope_frames(c, nominal_sun(c), 9, 1, &again);
  EXPECT_NE(other.gain, cond.gain);
  EXPECT_EQ(again.gain, cond.gain);
}

TEST(CameraEnvelope, BoresightShiftsTheFootprintByHeightTimesTangent) {
  // A misalignment of theta renders the frame the nadir camera sees from h tan(theta)
  // away: compare with the nominal camera moved by that much.
  Config c = world().config;
  c.envelope.boresight_sigma_deg = 0.3;
  CameraConditions cond;
  const auto frames = envelope_frames(c, nominal_sun(c), 21, 1, &cond);
  ASSERT_NE(cond.boresight_x_deg, 0.0);
  const Scenario s = sample_scenarios(c, 3, 1)[0];
  const double h = s.r0_m.z() - world().terrain->ground_z_m(s.r0_m.x(), s.r0_m.y());
  const double rad = 3.14159265358979323846 / 180.0;
  const Vec3 moved(s.r0_m.x() + h * std::tan(cond.boresight_x_deg * rad),
                   s.r0_m.y() + h * std::tan(cond.boresight_y_deg * rad), s.r0_m.z());
  std::vector<float> expect;
  world().fast->render(moved, PinholeCamera::from(c.camera), expect);
  EXPECT_EQ(frames[0], expect);
  std::vector<float> nadir;
  world().fast->render(s.r0_m, PinholeCamera::from(c.camera), nadir);
  EXPECT_NE(frames[0], nadir);
}

TEST(CameraEnvelope, SunGridPicksTheNearestNode) {
  Config c;
  c.envelope.sun_elevation_below_deg = 20.0;  // 10 .. 45 deg in 8 nodes: 5 deg apart
  c.envelope.sun_elevation_above_deg = 15.0;
  c.envelope.sun_azimuth_spread_deg = 30.0;  // 120 .. 180 deg in 7 nodes: 10 deg apart
  const SunGrid g = sun_grid(c.camera, c.envelope);
  ASSERT_EQ(g.size(), 56);
  EXPECT_DOUBLE_EQ(g.elevation(0), 10.0);
  EXPECT_DOUBLE_EQ(g.elevation(7), 45.0);
  EXPECT_DOUBLE_EQ(g.azimuth(3), 150.0);
  EXPECT_EQ(g.nearest(12.4, 124.9), 0);
  EXPECT_EQ(g.nearest(12.6, 125.1), 1 * 7 + 1);
  EXPECT_EQ(g.nearest(80.0, 400.0), 7 * 7 + 6);  // clamped to the grid
  EXPECT_EQ(sun_grid(Config{}.camera, Config{}.envelope).size(), 1);
}

TEST(CameraEnvelope, DrawingNodesGivesEverySunTheSameShareTheNearestNodeStarvesTheCorners) {
  Config c;
  c.envelope.sun_elevation_below_deg = 20.0;  // 7 x 6 nodes, as the training envelope
  c.envelope.sun_elevation_above_deg = 15.0;
  c.envelope.sun_azimuth_spread_deg = 30.0;
  c.envelope.sun_elevation_steps = 7;
  c.envelope.sun_azimuth_steps = 6;
  const SunGrid g = sun_grid(c.camera, c.envelope);
  ASSERT_EQ(g.size(), 42);
  // A uniform lattice of draws (u in [0, 1) per axis, 420 x 420).
  const int n = 420;
  std::vector<int> by_node(42, 0), by_nearest(42, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double ue = (i + 0.5) / n, ua = (j + 0.5) / n;
      ++by_node[static_cast<size_t>(g.node_of(ue, ua))];
      ++by_nearest[static_cast<size_t>(
          g.nearest(g.el_lo + (g.el_hi - g.el_lo) * ue, g.az_lo + (g.az_hi - g.az_lo) * ua))];
    }
  }
  for (int k = 0; k < 42; ++k) EXPECT_EQ(by_node[static_cast<size_t>(k)], n * n / 42) << k;
  const int corner = by_nearest[0], inner = by_nearest[1 * 6 + 1];  // (10 deg, 120 deg), an inner node
  EXPECT_NEAR(static_cast<double>(corner) / inner, 0.25, 0.02);
  EXPECT_EQ(g.node_of(0.0, 0.0), 0);
  EXPECT_EQ(g.node_of(0.999999, 0.999999), 41);
}

TEST(CameraEnvelope, EpisodesDrawTheirSunFromTheBank) {
  // Two nodes, the second a renderer at another sun: episodes land on both, and an
  // episode's frames are those of its node's renderer.
  Config c = world().config;
  c.envelope.sun_elevation_above_deg = 15.0;
  c.envelope.sun_elevation_steps = 2;
  c.envelope.sun_azimuth_steps = 1;
  CameraParams high = c.camera;
  high.sun_elevation_deg = 45.0;
  const auto high_renderer = make_renderer("fast", world().terrain, high);
  const std::vector<SunNode> suns = {SunNode{30.0, 150.0, world().fast}, SunNode{45.0, 150.0, high_renderer}};
  int seen[2] = {0, 0};
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    CameraConditions cond;
    const auto frames = envelope_frames(c, suns, seed, 1, &cond);
    const int node = cond.sun_elevation_deg == 45.0 ? 1 : 0;
    ++seen[node];
    const Scenario s = sample_scenarios(c, 3, 1)[0];
    std::vector<float> expect;
    suns[static_cast<size_t>(node)].renderer->render(s.r0_m, PinholeCamera::from(c.camera), expect);
    EXPECT_EQ(frames[0], expect) << "seed " << seed;
  }
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
}

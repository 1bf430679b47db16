#include "sim/terrain/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/rng.hpp"

namespace pinpoint {
namespace {

constexpr double kRelief_m = 100.0;  // relief allowance in the footprint size
constexpr double kHurst = 0.85;

struct Crater {
  double x_m, y_m, d_m, age;
};

// Value noise lattice value in [-1, 1] for (octave, ix, iy).
double lattice(uint64_t seed, int octave, int64_t ix, int64_t iy) {
  uint64_t h = splitmix64(seed ^ (static_cast<uint64_t>(octave) * 0x9E3779B97F4A7C15ull));
  h = splitmix64(h ^ static_cast<uint64_t>(ix));
  h = splitmix64(h ^ static_cast<uint64_t>(iy) * 0xD1B54A32D192ED03ull);
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double quintic(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Adds one octave of value noise with lattice spacing `cell` posts and amplitude `amp`.
void add_octave(HeightField& f, uint64_t seed, int octave, int cell, double amp) {
  const int nx = f.cols / cell + 2;
  const int ny = f.rows / cell + 2;
  std::vector<double> lat(static_cast<size_t>(nx) * static_cast<size_t>(ny));
  for (int b = 0; b < ny; ++b) {
    for (int a = 0; a < nx; ++a) lat[static_cast<size_t>(b) * nx + a] = amp * lattice(seed, octave, a, b);
  }
  std::vector<double> wx(static_cast<size_t>(f.cols));
  for (int j = 0; j < f.cols; ++j) wx[static_cast<size_t>(j)] = quintic(static_cast<double>(j % cell) / cell);
  for (int i = 0; i < f.rows; ++i) {
    const int b = i / cell;
    const double wy = quintic(static_cast<double>(i % cell) / cell);
    const double* r0 = &lat[static_cast<size_t>(b) * nx];
    const double* r1 = r0 + nx;
    float* out = &f.z_m[f.index(i, 0)];
    for (int j = 0; j < f.cols; ++j) {
      const int a = j / cell;
      const double w = wx[static_cast<size_t>(j)];
      const double v0 = r0[a] + w * (r0[a + 1] - r0[a]);
      const double v1 = r1[a] + w * (r1[a + 1] - r1[a]);
      out[j] += static_cast<float>(v0 + wy * (v1 - v0));
    }
  }
}

// Crater relief at normalised radius rho = r / R (relative to the local mean level) for
// degradation k in [0, 1]: fresh bowl + rim + ejecta blended into a soft dimple.
double crater_profile(double rho, double d_m, double k) {
  const double depth = 0.2 * d_m * (1.0 - 0.8 * k);
  const double rim = 0.04 * d_m * (1.0 - k) * (1.0 - k);
  double fresh = 0.0;
  if (rho < 1.0) {
    fresh = -depth + (depth + rim) * rho * rho;
  } else if (rho < 3.0) {
    const double t = (rho - 1.0) / 2.0;
    fresh = rim / (rho * rho * rho) * (1.0 - t * t);
  }
  double soft = 0.0;
  if (rho < 1.3) soft = -0.7 * depth * 0.5 * (1.0 + std::cos(M_PI * rho / 1.3));
  soft += 0.5 * rim * std::exp(-(rho - 1.05) * (rho - 1.05) / 0.06);
  return (1.0 - k) * fresh + k * soft;
}

void add_crater(HeightField& f, const Crater& c, double k, Rng& rng, bool boulders, bool albedo, int* n_boulders) {
  const double r_m = 0.5 * c.d_m;
  const double reach = (k < 0.95 ? 3.0 : 1.4) * r_m;
  const int j0 = std::max(0, static_cast<int>(std::floor((c.x_m - reach - f.x0_m) / f.post_m)));
  const int j1 = std::min(f.cols - 1, static_cast<int>(std::ceil((c.x_m + reach - f.x0_m) / f.post_m)));
  const int i0 = std::max(0, static_cast<int>(std::floor((c.y_m - reach - f.y0_m) / f.post_m)));
  const int i1 = std::min(f.rows - 1, static_cast<int>(std::ceil((c.y_m + reach - f.y0_m) / f.post_m)));
  if (j0 > j1 || i0 > i1) return;
  // Level the crater is cut into: the pre-existing height at its centre (clamped inside).
  const int ci = std::clamp(static_cast<int>(std::lround((c.y_m - f.y0_m) / f.post_m)), 0, f.rows - 1);
  const int cj = std::clamp(static_cast<int>(std::lround((c.x_m - f.x0_m) / f.post_m)), 0, f.cols - 1);
  const double z_ref = f.at(ci, cj);
  const double fresh = 1.0 - k;
  for (int i = i0; i <= i1; ++i) {
    const double dy = f.y0_m + i * f.post_m - c.y_m;
    for (int j = j0; j <= j1; ++j) {
      const double dx = f.x0_m + j * f.post_m - c.x_m;
      const double rho = std::sqrt(dx * dx + dy * dy) / r_m;
      if (rho >= 3.0) continue;
      float& z = f.z_m[f.index(i, j)];
      double zn = z;
      if (rho < 1.0) {  // excavation: the floor forgets the older relief
        const double w = fresh * (1.0 - rho * rho);
        zn = zn * (1.0 - w) + z_ref * w;
      }
      z = static_cast<float>(zn + crater_profile(rho, c.d_m, k));
      if (albedo && fresh > 0.6) {
        const double e = rho < 1.0 ? 0.7 : 1.0 / (rho * rho);
        f.albedo[f.index(i, j)] *= static_cast<float>(1.0 + 0.35 * (fresh - 0.6) / 0.4 * e);
      }
    }
  }
  if (!boulders || k > 0.3 || c.d_m < 40.0) return;
  const int n = static_cast<int>(0.4 * c.d_m);
  for (int b = 0; b < n; ++b) {
    const double rho = 0.9 + 1.2 * rng.uniform() * rng.uniform();
    const double phi = 2.0 * M_PI * rng.uniform();
    const double size_m = 1.0 + 3.0 * rng.uniform() * rng.uniform();
    const double bx = c.x_m + rho * r_m * std::cos(phi);
    const double by = c.y_m + rho * r_m * std::sin(phi);
    const double rad = std::max(0.5 * size_m, f.post_m);
    const double hgt = 0.6 * size_m;
    const int bj0 = std::max(0, static_cast<int>(std::floor((bx - rad - f.x0_m) / f.post_m)));
    const int bj1 = std::min(f.cols - 1, static_cast<int>(std::ceil((bx + rad - f.x0_m) / f.post_m)));
    const int bi0 = std::max(0, static_cast<int>(std::floor((by - rad - f.y0_m) / f.post_m)));
    const int bi1 = std::min(f.rows - 1, static_cast<int>(std::ceil((by + rad - f.y0_m) / f.post_m)));
    for (int i = bi0; i <= bi1; ++i) {
      for (int j = bj0; j <= bj1; ++j) {
        const double dx = f.x0_m + j * f.post_m - bx, dy = f.y0_m + i * f.post_m - by;
        const double q = std::sqrt(dx * dx + dy * dy) / rad;
        if (q < 1.0) f.z_m[f.index(i, j)] += static_cast<float>(hgt * 0.5 * (1.0 + std::cos(M_PI * q)));
      }
    }
    *n_boulders += 1;
  }
}

}  // namespace

Extent required_extent(const Config& c) {
  const double half_ratio = 0.5 * c.camera.sensor_mm / c.camera.focal_mm;
  const double alt_max = c.initial.r_max_m.z() + c.target.height_above_ground_m + kRelief_m;
  const double hw = half_ratio * alt_max + c.terrain.margin_m;
  return {std::min(c.initial.r_min_m.x(), 0.0) - hw, std::max(c.initial.r_max_m.x(), 0.0) + hw,
          std::min(c.initial.r_min_m.y(), 0.0) - hw, std::max(c.initial.r_max_m.y(), 0.0) + hw};
}

HeightField generate_lunar_terrain(const TerrainParams& p, const Extent& e, double base_z_m, ProceduralStats* stats) {
  HeightField f;
  f.post_m = p.post_m;
  f.cols = static_cast<int>(std::ceil((e.x_max_m - e.x_min_m) / p.post_m)) + 1;
  f.rows = static_cast<int>(std::ceil((e.y_max_m - e.y_min_m) / p.post_m)) + 1;
  f.x0_m = e.x_min_m;
  f.y0_m = e.y_min_m;
  f.z_m.assign(static_cast<size_t>(f.rows) * static_cast<size_t>(f.cols), 0.0f);
  if (p.albedo_variation) f.albedo.assign(f.z_m.size(), 1.0f);
  const uint64_t seed = derive_seed(static_cast<uint64_t>(p.seed), 0x7e44a1);

  // Multi-scale roughness: octaves from ~2 km down to 2 posts.
  int octave = 0;
  for (int cell = 1024; cell >= 2; cell /= 2, ++octave) {
    const double lambda_m = cell * p.post_m;
    if (lambda_m > 4096.0) continue;
    add_octave(f, seed, octave, cell, 2.5 * p.roughness_m * std::pow(lambda_m / 1000.0, kHurst));
  }

  // Craters: truncated power law N(>D) ~ D^-2 on [d_min, d_max], centres over the extent
  // padded by half the largest diameter, laid down oldest first.
  Rng rng(derive_seed(seed, 1));
  const double d_min = 4.0 * p.post_m;
  const double d_max = std::max(d_min * 1.01, p.crater_max_diameter_m);
  const double pad = 0.5 * d_max;
  const double area = (e.x_max_m - e.x_min_m + 2 * pad) * (e.y_max_m - e.y_min_m + 2 * pad);
  const double q = 1.0 - (d_min / d_max) * (d_min / d_max);
  const int64_t n = std::llround(p.crater_density * area / (d_min * d_min) * q);
  std::vector<Crater> craters(static_cast<size_t>(std::max<int64_t>(n, 0)));
  for (Crater& c : craters) {
    c.x_m = e.x_min_m - pad + rng.uniform() * (e.x_max_m - e.x_min_m + 2 * pad);
    c.y_m = e.y_min_m - pad + rng.uniform() * (e.y_max_m - e.y_min_m + 2 * pad);
    c.d_m = d_min / std::sqrt(1.0 - rng.uniform() * q);
    c.age = rng.uniform();
  }
  std::stable_sort(craters.begin(), craters.end(), [](const Crater& a, const Crater& b) { return a.age > b.age; });
  int n_boulders = 0;
  for (const Crater& c : craters) {
    // Small craters degrade faster: the same age leaves a 10 m crater softer than a 1 km one.
    const double k = std::min(1.0, c.age * (1.0 + 0.3 * std::log10(200.0 / c.d_m + 1.0)));
    add_crater(f, c, k, rng, p.boulders, p.albedo_variation, &n_boulders);
  }

  double mean = 0.0;
  for (float z : f.z_m) mean += z;
  mean /= static_cast<double>(f.z_m.size());
  for (float& z : f.z_m) z = static_cast<float>(z - mean + base_z_m);
  if (!f.albedo.empty()) {
    double am = 0.0;
    for (float a : f.albedo) am += a;
    am /= static_cast<double>(f.albedo.size());
    for (float& a : f.albedo) a = static_cast<float>(a / am);
  }
  if (stats) *stats = {static_cast<int>(craters.size()), n_boulders};
  return f;
}

}  // namespace pinpoint

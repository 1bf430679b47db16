#include "sim/camera/radiance_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace pinpoint {
namespace {

constexpr double kShadowOffset_m = 0.02;  // shadow rays start this far off the facet
constexpr int kCellsPerPacket = 8;        // x 2 triangles = one 16-ray packet
constexpr int kSatLevels = 7;             // level 6: 128 x 128 cells per block

// A triangle's geometry from its height gradient (dz/dx, dz/dy), its centroid and
// relative albedo: unit normal, mu0 = n . s, and the origin of its shadow ray.
struct Triangle {
  Vec3 n;
  double mu0;
  Vec3 origin;
  double albedo;
};

Triangle triangle(const Photometry& ph, double dzdx, double dzdy, const Vec3& centroid, double albedo) {
  Triangle t;
  t.n = Vec3(-dzdx, -dzdy, 1.0).normalized();
  t.mu0 = t.n.dot(ph.sun);
  t.origin = centroid + kShadowOffset_m * t.n;
  t.albedo = albedo;
  return t;
}

// Radiance-map channels {L0, Gx, Gy, Gz} of a lit (or dark: zeros) triangle.
void shade(const Photometry& ph, const Triangle& t, bool lit, double out[4]) {
  if (!lit) {
    out[0] = out[1] = out[2] = out[3] = 0.0;
    return;
  }
  const Vec3& n = t.n;
  const double mu0 = t.mu0;
  const double mu = kMuRef * n.z();
  const double c = ph.scale * t.albedo;
  out[0] = c * ph.law(mu0, mu);
  const double d = c * ph.law_dmu(mu0, mu);
  out[1] = d * n.x();
  out[2] = d * n.y();
  out[3] = d * n.z();
}

// Shades cells [j0, j0 + count) of cell row i into out[0..count); returns the number
// of triangles in cast shadow. One 16-ray packet; lanes 2k, 2k+1 = triangles A, B of
// cell j0 + k.
int shade_cells(const HeightField& f, const EmbreeScene& scene, const Photometry& ph, int i, int j0, int count,
                RadianceMap::Texel* out) {
  const double p = f.post_m;
  const double y = f.y0_m + i * p;
  Triangle tri[2 * kCellsPerPacket];
  alignas(64) int valid[16];
  RTCRay16 rays;
  for (int k = 0; k < 16; ++k) {
    valid[k] = 0;
    set_ray16_lane(rays, k, Vec3::Zero(), ph.sun, 0.0, 0.0);
  }
  for (int k = 0; k < count; ++k) {
    const int j = j0 + k;
    const double x = f.x0_m + j * p;
    const double z00 = f.at(i, j), z01 = f.at(i, j + 1), z10 = f.at(i + 1, j), z11 = f.at(i + 1, j + 1);
    // Triangle A {p00, p01, p10}, triangle B {p11, p10, p01} (HeightField convention).
    const Vec3 ca(x + p / 3.0, y + p / 3.0, (z00 + z01 + z10) / 3.0);
    const Vec3 cb(x + 2.0 * p / 3.0, y + 2.0 * p / 3.0, (z11 + z10 + z01) / 3.0);
    // Relative albedo at the centroids: the bilinear weights at (1/3, 1/3) and (2/3, 2/3).
    double alb_a = 1.0, alb_b = 1.0;
    if (!f.albedo.empty()) {
      const double a00 = f.albedo[f.index(i, j)], a01 = f.albedo[f.index(i, j + 1)];
      const double a10 = f.albedo[f.index(i + 1, j)], a11 = f.albedo[f.index(i + 1, j + 1)];
      alb_a = (4.0 * a00 + 2.0 * (a01 + a10) + a11) / 9.0;
      alb_b = (a00 + 2.0 * (a01 + a10) + 4.0 * a11) / 9.0;
    }
    tri[2 * k] = triangle(ph, (z01 - z00) / p, (z10 - z00) / p, ca, alb_a);
    tri[2 * k + 1] = triangle(ph, (z11 - z10) / p, (z11 - z01) / p, cb, alb_b);
    for (int e = 0; e < 2; ++e) {
      const Triangle& t = tri[2 * k + e];
      if (t.mu0 <= 0.0) continue;  // self-shadowed: no ray
      valid[2 * k + e] = -1;
      set_ray16_lane(rays, 2 * k + e, t.origin, ph.sun, 0.0, 1e6);
    }
  }
  scene.occluded16(valid, rays, /*coherent=*/true);
  int shadowed = 0;
  for (int k = 0; k < count; ++k) {
    double a[4], b[4];
    const bool lit_a = valid[2 * k] != 0 && !(rays.tfar[2 * k] < 0.0f);
    const bool lit_b = valid[2 * k + 1] != 0 && !(rays.tfar[2 * k + 1] < 0.0f);
    shadowed += (valid[2 * k] != 0 && !lit_a ? 1 : 0) + (valid[2 * k + 1] != 0 && !lit_b ? 1 : 0);
    shade(ph, tri[2 * k], lit_a, a);
    shade(ph, tri[2 * k + 1], lit_b, b);
    for (int c = 0; c < 4; ++c) out[k].c[c] = static_cast<float>(0.5 * (a[c] + b[c]));
  }
  return shadowed;
}

}  // namespace

RadianceMap::RadianceMap(std::shared_ptr<const Terrain> terrain, const Photometry& ph, int threads)
    : terrain_(std::move(terrain)), photometry_(ph) {
  rows_ = terrain_->field().rows;
  cols_ = terrain_->field().cols;
  shade_cells_into_sat0(threads);
  integrate_sat0();
  build_sat_pyramid();
  build_height_pyramid();
}

// Level 0 of the SAT is built in place: cell (i, j) is first stored at texel (i + 1, j + 1),
// row 0 and column 0 stay zero. Rows are shaded by `threads` workers (0: all cores).
void RadianceMap::shade_cells_into_sat0(int threads) {
  const HeightField& f = terrain_->field();
  const EmbreeScene& scene = terrain_->scene();
  const int crows = rows_ - 1, ccols = cols_ - 1;
  sat_.reserve(kSatLevels);
  sat_.push_back(SatLevel{rows_, cols_, 1.0, {}});
  std::vector<Texel>& sat0 = sat_[0].t;
  sat0.assign(static_cast<size_t>(rows_) * static_cast<size_t>(cols_), Texel{{0, 0, 0, 0}});
  std::atomic<int> next_row{0};
  std::atomic<long long> shadowed{0};
  auto worker = [&]() {
    long long local_shadowed = 0;
    for (int i = next_row++; i < crows; i = next_row++) {
      Texel* row = &sat0[static_cast<size_t>(i + 1) * static_cast<size_t>(cols_) + 1];
      for (int j0 = 0; j0 < ccols; j0 += kCellsPerPacket) {
        local_shadowed += shade_cells(f, scene, photometry_, i, j0, std::min(kCellsPerPacket, ccols - j0), row + j0);
      }
    }
    shadowed += local_shadowed;
  };
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int nt = std::max(1, threads > 0 ? threads : hw);
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  const double n_cells = static_cast<double>(crows) * static_cast<double>(ccols);
  shadow_fraction_ = static_cast<double>(shadowed.load()) / (2.0 * n_cells);
}

// Channel means (row-major over the cells), then level 0 overwritten with the SAT of
// (value - mean), accumulated in double.
void RadianceMap::integrate_sat0() {
  std::vector<Texel>& sat0 = sat_[0].t;
  const double n_cells = static_cast<double>(rows_ - 1) * static_cast<double>(cols_ - 1);
  double sum[4] = {0, 0, 0, 0};
  for (int i = 1; i < rows_; ++i) {
    const Texel* row = &sat0[static_cast<size_t>(i) * static_cast<size_t>(cols_)];
    for (int j = 1; j < cols_; ++j) {
      for (int c = 0; c < 4; ++c) sum[c] += row[j].c[c];
    }
  }
  for (int c = 0; c < 4; ++c) mean_[static_cast<size_t>(c)] = sum[c] / n_cells;
  std::vector<double> col_sum(static_cast<size_t>(cols_) * 4, 0.0);  // SAT of the previous texel row
  for (int i = 1; i < rows_; ++i) {
    double run[4] = {0, 0, 0, 0};
    for (int j = 1; j < cols_; ++j) {
      Texel& t = sat0[static_cast<size_t>(i) * cols_ + j];  // holds cell (i - 1, j - 1) until overwritten
      for (int c = 0; c < 4; ++c) {
        run[c] += t.c[c] - mean_[static_cast<size_t>(c)];
        double& cs = col_sum[static_cast<size_t>(j) * 4 + c];
        cs += run[c];  // SAT(i, j) = SAT(i - 1, j) + prefix of cell row i - 1 up to j - 1
        t.c[c] = static_cast<float>(cs);
      }
    }
  }
}

// SAT pyramid: subsampled level 0 (exact block sums), last block clamped to the edge.
void RadianceMap::build_sat_pyramid() {
  const int crows = rows_ - 1, ccols = cols_ - 1;
  for (int l = 1; l < kSatLevels; ++l) {
    const int step = 1 << l;
    if (step > ccols || step > crows) break;
    SatLevel s{(crows + step - 1) / step + 1, (ccols + step - 1) / step + 1, 1.0 / step, {}};
    s.t.resize(static_cast<size_t>(s.rows) * static_cast<size_t>(s.cols));
    const std::vector<Texel>& sat0 = sat_[0].t;
    for (int a = 0; a < s.rows; ++a) {
      const size_t src_row = static_cast<size_t>(std::min(a * step, crows)) * static_cast<size_t>(cols_);
      for (int b = 0; b < s.cols; ++b) {
        s.t[static_cast<size_t>(a) * s.cols + b] = sat0[src_row + static_cast<size_t>(std::min(b * step, ccols))];
      }
    }
    sat_.push_back(std::move(s));
  }
}

// Height pyramid: 2 x 2 means, the last row and column clamped (reserved: `prev` points
// into it).
void RadianceMap::build_height_pyramid() {
  const HeightField& f = terrain_->field();
  pyramid_.reserve(16);
  const std::vector<float>* prev = &f.z_m;
  int pr = f.rows, pc = f.cols;
  while (pr > 2 && pc > 2 && pyramid_.size() < 12) {
    Level l;
    l.rows = (pr + 1) / 2;
    l.cols = (pc + 1) / 2;
    l.z.resize(static_cast<size_t>(l.rows) * static_cast<size_t>(l.cols));
    for (int i = 0; i < l.rows; ++i) {
      for (int j = 0; j < l.cols; ++j) {
        double s = 0.0;
        int n = 0;
        for (int di = 0; di < 2; ++di) {
          for (int dj = 0; dj < 2; ++dj) {
            const int ii = std::min(2 * i + di, pr - 1), jj = std::min(2 * j + dj, pc - 1);
            s += (*prev)[static_cast<size_t>(ii) * pc + jj];
            ++n;
          }
        }
        l.z[static_cast<size_t>(i) * l.cols + j] = static_cast<float>(s / n);
      }
    }
    pyramid_.push_back(std::move(l));
    prev = &pyramid_.back().z;
    pr = pyramid_.back().rows;
    pc = pyramid_.back().cols;
  }
}

RadianceMap::SatView RadianceMap::sat_view(int level) const {
  const SatLevel& s = sat_[static_cast<size_t>(std::clamp(level, 0, sat_levels() - 1))];
  return SatView{s.t.data(), s.rows, s.cols, s.inv_scale, cols_ - 1.0, rows_ - 1.0};
}

void RadianceMap::sat_at(int level, double gx, double gy, double out[4]) const {
  sat_view(level).at(gx, gy, out);
  const double area = std::clamp(gx, 0.0, cols_ - 1.0) * std::clamp(gy, 0.0, rows_ - 1.0);
  for (int c = 0; c < 4; ++c) out[c] += mean_[static_cast<size_t>(c)] * area;
}

RadianceMap::HeightView RadianceMap::height_view(int level) const {
  const HeightField& f = terrain_->field();
  level = std::clamp(level, 0, static_cast<int>(pyramid_.size()));
  const double scale = static_cast<double>(1 << level);
  const float* z = level == 0 ? f.z_m.data() : pyramid_[static_cast<size_t>(level - 1)].z.data();
  const int rows = level == 0 ? f.rows : pyramid_[static_cast<size_t>(level - 1)].rows;
  const int cols = level == 0 ? f.cols : pyramid_[static_cast<size_t>(level - 1)].cols;
  // Texel a of level l averages posts [a 2^l, (a + 1) 2^l - 1]: centre at a 2^l + (2^l - 1) / 2.
  return HeightView{z, rows, cols, f.x0_m, f.y0_m, 1.0 / (f.post_m * scale), 0.5 * (scale - 1.0) / scale};
}

}  // namespace pinpoint

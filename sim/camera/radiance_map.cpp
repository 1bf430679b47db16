#include "sim/camera/radiance_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace pinpoint {
namespace {

constexpr double kShadowOffset_m = 0.02;  // shadow rays start this far off the facet

struct Facet {
  double l0, gx, gy, gz;
  bool shadowed;
};

// One triangle with corner heights (za, zb, zc) at horizontal offsets, given as a normal
// from its height gradient (dz/dx, dz/dy), its centroid and relative albedo.
Facet shade(const EmbreeScene& scene, const Photometry& ph, double dzdx, double dzdy, const Vec3& centroid, double albedo) {
  const Vec3 n = Vec3(-dzdx, -dzdy, 1.0).normalized();
  const double mu0 = n.dot(ph.sun);
  Facet f{0.0, 0.0, 0.0, 0.0, false};
  if (mu0 <= 0.0) return f;
  if (scene.occluded(centroid + kShadowOffset_m * n, ph.sun, 0.0, 1e6)) {
    f.shadowed = true;
    return f;
  }
  const double mu = kMuRef * n.z();
  const double c = ph.scale * albedo;
  f.l0 = c * mu0 / (mu0 + mu);
  const double d = -c * mu0 / ((mu0 + mu) * (mu0 + mu));
  f.gx = d * n.x();
  f.gy = d * n.y();
  f.gz = d * n.z();
  return f;
}

}  // namespace

RadianceMap::RadianceMap(std::shared_ptr<const Terrain> terrain, const Photometry& ph, int threads)
    : terrain_(std::move(terrain)), photometry_(ph) {
  const HeightField& f = terrain_->field();
  const EmbreeScene& scene = terrain_->scene();
  rows_ = f.rows;
  cols_ = f.cols;
  const int crows = rows_ - 1, ccols = cols_ - 1;
  const double p = f.post_m;
  std::vector<Texel> cells(static_cast<size_t>(crows) * static_cast<size_t>(ccols));
  std::atomic<int> next_row{0};
  std::atomic<long long> shadowed{0};
  auto worker = [&]() {
    long long local_shadowed = 0;
    for (int i = next_row++; i < crows; i = next_row++) {
      const double y = f.y0_m + i * p;
      for (int j = 0; j < ccols; ++j) {
        const double x = f.x0_m + j * p;
        const double z00 = f.at(i, j), z01 = f.at(i, j + 1), z10 = f.at(i + 1, j), z11 = f.at(i + 1, j + 1);
        // Triangle A {p00, p01, p10}, triangle B {p11, p10, p01} (HeightField convention).
        const Vec3 ca(x + p / 3.0, y + p / 3.0, (z00 + z01 + z10) / 3.0);
        const Vec3 cb(x + 2.0 * p / 3.0, y + 2.0 * p / 3.0, (z11 + z10 + z01) / 3.0);
        const Facet a = shade(scene, ph, (z01 - z00) / p, (z10 - z00) / p, ca, f.albedo_at(ca.x(), ca.y()));
        const Facet b = shade(scene, ph, (z11 - z10) / p, (z11 - z01) / p, cb, f.albedo_at(cb.x(), cb.y()));
        local_shadowed += (a.shadowed ? 1 : 0) + (b.shadowed ? 1 : 0);
        Texel& t = cells[static_cast<size_t>(i) * ccols + j];
        t.c[0] = static_cast<float>(0.5 * (a.l0 + b.l0));
        t.c[1] = static_cast<float>(0.5 * (a.gx + b.gx));
        t.c[2] = static_cast<float>(0.5 * (a.gy + b.gy));
        t.c[3] = static_cast<float>(0.5 * (a.gz + b.gz));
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
  shadow_fraction_ = static_cast<double>(shadowed.load()) / (2.0 * static_cast<double>(cells.size()));

  // Channel means, then the SAT of (value - mean) accumulated in double.
  for (int c = 0; c < 4; ++c) {
    double s = 0.0;
    for (const Texel& t : cells) s += t.c[c];
    mean_[static_cast<size_t>(c)] = s / static_cast<double>(cells.size());
  }
  sat_.assign(static_cast<size_t>(rows_) * static_cast<size_t>(cols_), Texel{{0, 0, 0, 0}});
  std::vector<double> col_sum(static_cast<size_t>(cols_) * 4, 0.0);  // SAT of the previous texel row
  for (int i = 1; i < rows_; ++i) {
    double run[4] = {0, 0, 0, 0};
    for (int j = 1; j < cols_; ++j) {
      const Texel& cell = cells[static_cast<size_t>(i - 1) * ccols + (j - 1)];
      Texel& out = sat_[static_cast<size_t>(i) * cols_ + j];
      for (int c = 0; c < 4; ++c) {
        run[c] += cell.c[c] - mean_[static_cast<size_t>(c)];
        double& cs = col_sum[static_cast<size_t>(j) * 4 + c];
        cs += run[c];  // SAT(i, j) = SAT(i - 1, j) + prefix of cell row i - 1 up to j - 1
        out.c[c] = static_cast<float>(cs);
      }
    }
  }

  // Height pyramid (reserved: `prev` points into it).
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

void RadianceMap::sat_at(double gx, double gy, double out[4]) const {
  gx = std::clamp(gx, 0.0, static_cast<double>(cols_ - 1));
  gy = std::clamp(gy, 0.0, static_cast<double>(rows_ - 1));
  const int j = std::min(static_cast<int>(gx), cols_ - 2);
  const int i = std::min(static_cast<int>(gy), rows_ - 2);
  const double fx = gx - j, fy = gy - i;
  const Texel* t0 = &sat_[static_cast<size_t>(i) * cols_ + j];
  const Texel* t1 = t0 + cols_;
  const double w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  const double area = gx * gy;
  for (int c = 0; c < 4; ++c) {
    out[c] = w00 * t0[0].c[c] + w01 * t0[1].c[c] + w10 * t1[0].c[c] + w11 * t1[1].c[c] + mean_[static_cast<size_t>(c)] * area;
  }
}

double RadianceMap::height_at_level(int level, double x_m, double y_m) const {
  const HeightField& f = terrain_->field();
  level = std::clamp(level, 0, static_cast<int>(pyramid_.size()));
  const double scale = static_cast<double>(1 << level);
  const float* z = level == 0 ? f.z_m.data() : pyramid_[static_cast<size_t>(level - 1)].z.data();
  const int rows = level == 0 ? f.rows : pyramid_[static_cast<size_t>(level - 1)].rows;
  const int cols = level == 0 ? f.cols : pyramid_[static_cast<size_t>(level - 1)].cols;
  // Texel a of level l averages posts [a 2^l, (a + 1) 2^l - 1]: centre at a 2^l + (2^l - 1) / 2.
  const double off = 0.5 * (scale - 1.0);
  const double gx = std::clamp(((x_m - f.x0_m) / f.post_m - off) / scale, 0.0, cols - 1.0);
  const double gy = std::clamp(((y_m - f.y0_m) / f.post_m - off) / scale, 0.0, rows - 1.0);
  const int j = std::min(static_cast<int>(gx), cols - 2), i = std::min(static_cast<int>(gy), rows - 2);
  const double fx = gx - j, fy = gy - i;
  const float* r0 = z + static_cast<size_t>(i) * cols + j;
  const float* r1 = r0 + cols;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

}  // namespace pinpoint

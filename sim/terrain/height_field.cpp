#include "sim/terrain/height_field.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace pinpoint {
namespace {
struct CellPos {
  int i, j;
  double fx, fy;
};
CellPos locate(const HeightField& f, double x_m, double y_m) {
  const double gx = (x_m - f.x0_m) / f.post_m;
  const double gy = (y_m - f.y0_m) / f.post_m;
  int j = std::min(static_cast<int>(std::floor(gx)), f.cols - 2);
  int i = std::min(static_cast<int>(std::floor(gy)), f.rows - 2);
  j = std::max(j, 0);
  i = std::max(i, 0);
  return {i, j, gx - j, gy - i};
}
}  // namespace

double HeightField::height_at(double x_m, double y_m) const {
  const CellPos c = locate(*this, x_m, y_m);
  const double z00 = at(c.i, c.j), z01 = at(c.i, c.j + 1), z10 = at(c.i + 1, c.j), z11 = at(c.i + 1, c.j + 1);
  // zRC: R along y (row), C along x (column).
  if (c.fx + c.fy <= 1.0) return z00 + c.fx * (z01 - z00) + c.fy * (z10 - z00);
  return z11 + (1.0 - c.fx) * (z10 - z11) + (1.0 - c.fy) * (z01 - z11);
}

double HeightField::albedo_at(double x_m, double y_m) const {
  if (albedo.empty()) return 1.0;
  const CellPos c = locate(*this, x_m, y_m);
  auto a = [&](int di, int dj) { return static_cast<double>(albedo[index(c.i + di, c.j + dj)]); };
  return (1 - c.fy) * ((1 - c.fx) * a(0, 0) + c.fx * a(0, 1)) + c.fy * ((1 - c.fx) * a(1, 0) + c.fx * a(1, 1));
}

void validate_height_field(const HeightField& f, const std::string& what) {
  if (f.rows < 2 || f.cols < 2) {
    throw InputError(what + ": height field of " + std::to_string(f.cols) + " x " + std::to_string(f.rows) +
                     " posts is too small (need 2 x 2)");
  }
  if (f.z_m.size() != static_cast<size_t>(f.rows) * static_cast<size_t>(f.cols))
    throw InputError(what + ": height field size does not match rows x cols");
  if (!f.albedo.empty() && f.albedo.size() != f.z_m.size())
    throw InputError(what + ": albedo map size does not match the height field");
  if (!(f.post_m > 0.0) || !std::isfinite(f.post_m)) throw InputError(what + ": post spacing must be positive");
  for (size_t k = 0; k < f.z_m.size(); ++k) {
    if (!std::isfinite(f.z_m[k])) {
      throw InputError(what + ": non-finite height at row " + std::to_string(k / static_cast<size_t>(f.cols)) +
                       ", column " + std::to_string(k % static_cast<size_t>(f.cols)));
    }
  }
}

HeightStats height_stats(const HeightField& f) {
  HeightStats s{1e300, -1e300, 0.0};
  double sum = 0.0;
  for (float z : f.z_m) {
    s.min_m = std::min(s.min_m, static_cast<double>(z));
    s.max_m = std::max(s.max_m, static_cast<double>(z));
    sum += z;
  }
  s.mean_m = f.z_m.empty() ? 0.0 : sum / static_cast<double>(f.z_m.size());
  return s;
}

}  // namespace pinpoint

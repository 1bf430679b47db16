// A regular height field in the target frame (x downrange, y crossrange, z up; metres).
// Posts are stored row-major: index = row * cols + col; column j lies at
// x = x0_m + j * post_m (increasing x), row i at y = y0_m + i * post_m (increasing y,
// so row 0 is the SOUTH / -y edge; GeoTIFFs, whose row 0 is north, are flipped on import).
// z_m holds the ground z of each post in the target frame (flat ground of the default
// configuration is z = -1000 m). albedo, when not empty, holds a relative albedo factor
// (1 = the configured normal albedo) per post.
//
// The surface between posts is the triangulation Embree uses for RTC_GEOMETRY_TYPE_GRID:
// each cell (row i, column j) is split along the diagonal from post (i, j+1) to post
// (i+1, j) into the triangles {p00, p01, p10} (fx + fy <= 1) and {p11, p10, p01}, where
// pRC = post (i + R, j + C), fx = fraction of the cell along x, fy along y (Embree's quad
// split v0 v1 v3 / v2 v3 v1 with u along the grid's columns). height_at() evaluates exactly
// that surface, so it agrees with a vertical Embree ray to float rounding.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace pinpoint {

struct HeightField {
  int rows = 0;
  int cols = 0;
  double post_m = 1.0;
  double x0_m = 0.0;  // x of column 0
  double y0_m = 0.0;  // y of row 0
  std::vector<float> z_m;
  std::vector<float> albedo;  // empty: uniform

  size_t index(int row, int col) const {
    return static_cast<size_t>(row) * static_cast<size_t>(cols) + static_cast<size_t>(col);
  }
  float at(int row, int col) const { return z_m[index(row, col)]; }
  double x_max_m() const { return x0_m + (cols - 1) * post_m; }
  double y_max_m() const { return y0_m + (rows - 1) * post_m; }
  bool contains(double x_m, double y_m) const {
    return x_m >= x0_m && x_m <= x_max_m() && y_m >= y0_m && y_m <= y_max_m();
  }
  // Ground z on the triangulated surface; requires contains(x, y).
  double height_at(double x_m, double y_m) const;
  // Relative albedo (bilinear; 1 when uniform); requires contains(x, y).
  double albedo_at(double x_m, double y_m) const;
};

// Extent check with a clear message; throws InputError naming `what` when the field is
// empty, has fewer than 2 x 2 posts, or contains non-finite heights.
void validate_height_field(const HeightField& f, const std::string& what);

struct HeightStats {
  double min_m;
  double max_m;
  double mean_m;
};
HeightStats height_stats(const HeightField& f);

}  // namespace pinpoint

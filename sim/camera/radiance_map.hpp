// The fast path's precomputation, per sun direction: every terrain cell (the square
// between four posts) shaded and shadowed once with Embree, then integrated into a
// summed-area table (SAT), plus a box-filtered height pyramid for parallax.
//
// Shading: each cell is the two triangles of the Embree grid; each triangle contributes
// half the cell's area with its facet normal n, its cast shadow (a shadow ray from its
// centroid towards the sun) and the relative albedo at its centroid. Because the view
// direction v changes across the image (+/- 20 degrees), the Lommel-Seeliger radiance is
// stored as its first-order expansion in mu = n . v about mu* = kMuRef n_z (the view
// cosine of the middle of the field, kMuRef = 0.95):
//   L(v) = L0 + G . (v - kMuRef e_z),  L0 = c a vis f(mu0, mu*),  G = c a vis (df/dmu)(mu0, mu*) n,
// f(mu0, mu) = mu0 / (mu0 + mu); the second-order error 0.5 f'' (mu - mu*)^2 stays near
// 1e-3 of full scale at the image corners on flat ground. Channels: {L0, Gx, Gy, Gz}.
//
// SAT layout: (rows x cols) texels over the (rows-1) x (cols-1) cells of the height field;
// texel (i, j) = sum of cells with row < i and column < j, in cell units, minus the
// channel mean times the cell count (kept small, so float storage stays accurate; the
// sums are accumulated in double). Integral over an axis-aligned box of the
// piecewise-constant cell field = the usual four-corner difference of the SAT's bilinear
// interpolation, which is exact for boxes with fractional corners.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "sim/camera/photometry.hpp"
#include "sim/terrain/terrain.hpp"

namespace pinpoint {

constexpr double kMuRef = 0.95;

class RadianceMap {
 public:
  // threads: 0 = hardware concurrency (the result does not depend on it).
  RadianceMap(std::shared_ptr<const Terrain> terrain, const Photometry& photometry, int threads = 0);

  struct Texel {
    float c[4];
  };
  const Terrain& terrain() const { return *terrain_; }
  const Photometry& photometry() const { return photometry_; }
  // SAT at the continuous cell coordinates (gx, gy) = ((x - x0) / post, (y - y0) / post),
  // clamped to the map; out[] gets the four channels with the means added back.
  void sat_at(double gx, double gy, double out[4]) const;
  // Height pyramid: level 0 = posts, level l = 2^l x 2^l box means. Bilinear sample at
  // (x, y) [m] on level l (clamped to the terrain).
  double height_at_level(int level, double x_m, double y_m) const;
  int levels() const { return static_cast<int>(pyramid_.size()) + 1; }
  // Fraction of the terrain's triangles in cast shadow (diagnostics).
  double shadow_fraction() const { return shadow_fraction_; }

 private:
  struct Level {
    int rows, cols;
    std::vector<float> z;
  };
  std::shared_ptr<const Terrain> terrain_;
  Photometry photometry_;
  int rows_ = 0, cols_ = 0;  // SAT texels = posts
  std::vector<Texel> sat_;
  std::array<double, 4> mean_{};
  std::vector<Level> pyramid_;  // levels 1..L (level 0 is the height field itself)
  double shadow_fraction_ = 0.0;
};

}  // namespace pinpoint

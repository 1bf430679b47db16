// The fast path's precomputation, per sun direction: every terrain cell (the square
// between four posts) shaded and shadowed once with Embree, then integrated into a
// summed-area table (SAT), plus a box-filtered height pyramid for parallax.
//
// Shading: each cell is the two triangles of the Embree grid; each triangle contributes
// half the cell's area with its facet normal n, its cast shadow (a shadow ray from its
// centroid towards the sun) and the relative albedo at its centroid. Because the view
// direction v changes across the image (+/- 20 degrees), the radiance (photometry.hpp) is
// stored as its first-order expansion in mu = n . v about mu* = kMuRef n_z (the view
// cosine of the middle of the field, kMuRef = 0.95):
//   L(v) = L0 + G . (v - kMuRef e_z),  L0 = c a vis f(mu0, mu*),  G = c a vis (df/dmu)(mu0, mu*) n,
// f(mu0, mu) the photometric law (Lommel-Seeliger: mu0 / (mu0 + mu)); the second-order error 0.5 f'' (mu - mu*)^2 stays near
// 1e-3 of full scale at the image corners on flat ground. Channels: {L0, Gx, Gy, Gz}.
//
// SAT layout: (rows x cols) texels over the (rows-1) x (cols-1) cells of the height field;
// texel (i, j) = sum of cells with row < i and column < j, in cell units, minus the
// channel mean times the cell count (kept small, so float storage stays accurate; the
// sums are accumulated in double). Integral over an axis-aligned box of the
// piecewise-constant cell field = the usual four-corner difference of the SAT's bilinear
// interpolation, which is exact for boxes with fractional corners.
//
// SAT pyramid: level l keeps every 2^l-th texel of level 0 in each direction (texel
// (a, b) = level-0 texel (min(a 2^l, rows-1), min(b 2^l, cols-1))), i.e. the exact SAT of
// the 2^l x 2^l block sums; its bilinear interpolation integrates the field with each
// block taken as uniform, so only the blocks cut by a box's edges are approximated.
// Levels 1.. are 4, 16, ... times smaller than level 0 (77 MB for the default terrain):
// a frame whose pixels span many cells reads a coarse level that stays in cache.
//
// Shadow rays: cast 16 at a time (8 cells x 2 triangles of one row, rtcOccluded16,
// coherent). Rows are shared out between threads; every cell's value depends only on
// the cell, so the map is bit-identical for any thread count.
#pragma once
#include <algorithm>
#include <array>
#include <memory>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  // clamped to the map, read from pyramid level `level` (0 = exact); out[] gets the four
  // channels with the means added back.
  void sat_at(double gx, double gy, double out[4]) const { sat_at(0, gx, gy, out); }
  void sat_at(int level, double gx, double gy, double out[4]) const;
  int sat_levels() const { return static_cast<int>(sat_.size()); }
  const std::array<double, 4>& channel_means() const { return mean_; }
  // Texels of SAT level l, row-major (for tests).
  const std::vector<Texel>& sat_texels(int level) const { return sat_[static_cast<size_t>(level)].t; }

  // One SAT level for inner loops: at(gx, gy) = the bilinear interpolation of the stored
  // texels (the means NOT added back: a box's four-corner difference gets them once, as
  // mean * area). (gx, gy) in level-0 cell coordinates, clamped to the map. A look-up
  // splits into locate() of each coordinate (texel column j / row i and fraction; shared
  // by the look-ups on the same line) and bilinear() at texel index i * cols + j.
  struct SatView {
    const Texel* t;
    int rows, cols;
    double inv_scale, gx_max, gy_max;
    struct Split {
      size_t offset;  // j, or i * cols
      double frac;
    };
    Split locate_x(double gx) const {
      const double u = std::clamp(gx, 0.0, gx_max) * inv_scale;
      const int j = std::min(static_cast<int>(u), cols - 2);
      return Split{static_cast<size_t>(j), u - j};
    }
    Split locate_y(double gy) const {
      const double u = std::clamp(gy, 0.0, gy_max) * inv_scale;
      const int i = std::min(static_cast<int>(u), rows - 2);
      return Split{static_cast<size_t>(i) * static_cast<size_t>(cols), u - i};
    }
    inline void bilinear(const Split& x, const Split& y, double out[4]) const;
    void at(double gx, double gy, double out[4]) const { bilinear(locate_x(gx), locate_y(gy), out); }
  };
  SatView sat_view(int level) const;

  // Height pyramid: level 0 = posts, level l = 2^l x 2^l box means. Bilinear sample at
  // (x, y) [m] on level l (clamped to the terrain).
  struct HeightView {
    const float* z;
    int rows, cols;
    double x0_m, y0_m, inv_step_m, off;  // g = (x - x0) * inv_step - off
    inline double at(double x_m, double y_m) const;
  };
  HeightView height_view(int level) const;
  double height_at_level(int level, double x_m, double y_m) const { return height_view(level).at(x_m, y_m); }
  int levels() const { return static_cast<int>(pyramid_.size()) + 1; }
  // Fraction of the terrain's triangles in cast shadow (diagnostics).
  double shadow_fraction() const { return shadow_fraction_; }

 private:
  struct Level {
    int rows, cols;
    std::vector<float> z;
  };
  struct SatLevel {
    int rows, cols;    // texels
    double inv_scale;  // 2^-level: level-0 cell coordinates to this level's
    std::vector<Texel> t;
  };
  // The constructor's steps, in order.
  void shade_cells_into_sat0(int threads);
  void integrate_sat0();
  void build_sat_pyramid();
  void build_height_pyramid();
  std::shared_ptr<const Terrain> terrain_;
  Photometry photometry_;
  int rows_ = 0, cols_ = 0;    // level-0 SAT texels = posts
  std::vector<SatLevel> sat_;  // level 0 = full resolution
  std::array<double, 4> mean_{};
  std::vector<Level> pyramid_;  // levels 1..L (level 0 is the height field itself)
  double shadow_fraction_ = 0.0;
};

void RadianceMap::SatView::bilinear(const Split& x, const Split& y, double out[4]) const {
  const double fx = x.frac, fy = y.frac;
  const float* t0 = t[y.offset + x.offset].c;
  const float* t1 = t0 + 4 * static_cast<size_t>(cols);
  const double w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
#if defined(__SSE2__)
  // The same double arithmetic as the loop below, two channels per instruction.
  const __m128 a = _mm_loadu_ps(t0), b = _mm_loadu_ps(t0 + 4), c = _mm_loadu_ps(t1), d = _mm_loadu_ps(t1 + 4);
  const __m128d v00 = _mm_set1_pd(w00), v01 = _mm_set1_pd(w01), v10 = _mm_set1_pd(w10), v11 = _mm_set1_pd(w11);
  const __m128d lo =
      _mm_add_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(v00, _mm_cvtps_pd(a)), _mm_mul_pd(v01, _mm_cvtps_pd(b))),
                            _mm_mul_pd(v10, _mm_cvtps_pd(c))),
                 _mm_mul_pd(v11, _mm_cvtps_pd(d)));
  const __m128d hi = _mm_add_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(v00, _mm_cvtps_pd(_mm_movehl_ps(a, a))),
                                                      _mm_mul_pd(v01, _mm_cvtps_pd(_mm_movehl_ps(b, b)))),
                                           _mm_mul_pd(v10, _mm_cvtps_pd(_mm_movehl_ps(c, c)))),
                                _mm_mul_pd(v11, _mm_cvtps_pd(_mm_movehl_ps(d, d))));
  _mm_storeu_pd(out, lo);
  _mm_storeu_pd(out + 2, hi);
#else
  for (int k = 0; k < 4; ++k) out[k] = w00 * t0[k] + w01 * t0[4 + k] + w10 * t1[k] + w11 * t1[4 + k];
#endif
}

double RadianceMap::HeightView::at(double x_m, double y_m) const {
  const double gx = std::clamp((x_m - x0_m) * inv_step_m - off, 0.0, cols - 1.0);
  const double gy = std::clamp((y_m - y0_m) * inv_step_m - off, 0.0, rows - 1.0);
  const int j = std::min(static_cast<int>(gx), cols - 2), i = std::min(static_cast<int>(gy), rows - 2);
  const double fx = gx - j, fy = gy - i;
  const float* r0 = z + static_cast<size_t>(i) * static_cast<size_t>(cols) + static_cast<size_t>(j);
  const float* r1 = r0 + cols;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

}  // namespace pinpoint

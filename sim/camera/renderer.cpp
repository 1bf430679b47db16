#include "sim/camera/renderer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/rng.hpp"

namespace pinpoint {
namespace {

[[noreturn]] void throw_outside(const Vec3& r, const Terrain& t, double x, double y) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "camera at (%.1f, %.1f, %.1f) m sees ground at (%.1f, %.1f) m, outside the terrain ",
                r.x(), r.y(), r.z(), x, y);
  throw OutOfTerrainError(std::string(buf) + t.extent_text() + " (enlarge terrain.margin_m, or use a larger DTM)");
}

}  // namespace

void Renderer::render(const Vec3& r_cam_m, const PinholeCamera& cam, std::vector<float>& pixels) const {
  RenderScratch s;
  pixels.resize(static_cast<size_t>(cam.size) * static_cast<size_t>(cam.size));
  render(r_cam_m, cam, s, pixels.data());
}

namespace {

// The footprint's altitude and the two pyramid levels a frame reads: the height level of
// the corner projection and the SAT level of the pixel boxes.
struct FootprintLevels {
  double alt = 0.0;  // over the terrain smoothed at the scale of the footprint
  int height_level = 0;
  int sat_level = 0;
};
FootprintLevels footprint_levels(const RadianceMap& m, const Vec3& r, const PinholeCamera& cam,
                                 double min_cells_per_pixel) {
  const HeightField& f = m.terrain().field();
  const int n = cam.size;
  const double k = cam.k();
  const double inv_p = 1.0 / f.post_m;
  // Altitude over the terrain smoothed at the scale of the whole footprint.
  double h = m.height_at_level(m.levels() - 1, r.x(), r.y());
  double alt = r.z() - h;
  if (!(alt > 0.0)) throw_outside(r, m.terrain(), r.x(), r.y());
  const int top = m.levels() - 1;
  const int full_level = std::clamp(static_cast<int>(std::floor(std::log2(alt * k * 0.25 * inv_p))), 0, top);
  h = m.height_at_level(full_level, r.x(), r.y());
  alt = r.z() - h;
  if (!(alt > 0.0)) throw_outside(r, m.terrain(), r.x(), r.y());
  FootprintLevels out;
  out.alt = alt;
  const double pixel_cells = alt * k / n * inv_p;
  out.height_level = std::clamp(static_cast<int>(std::lround(std::log2(std::max(pixel_cells, 1.0)))), 0, top);
  // SAT level: the coarsest whose blocks still leave min_cells_per_pixel per pixel side.
  out.sat_level = std::clamp(static_cast<int>(std::floor(std::log2(std::max(pixel_cells / min_cells_per_pixel, 1.0)))),
                             0, m.sat_levels() - 1);
  return out;
}

// The frame's work arrays in the scratch buffer (no allocation after the first frame).
struct FrameArrays {
  double* cx;  // corner (b, a) in cell coordinates at b * nc + a
  double* cy;
  double* ex;      // mid-point x of vertical edge (i, a) at i * nc + a
  double* ey;      // mid-point y of horizontal edge (b, j) at b * n + j
  double* tx_mid;  // pixel centre directions
  double* ty_mid;
  RadianceMap::SatView::Split* sx;  // vertical edge (i, a) at i * nc + a
  RadianceMap::SatView::Split* sy;  // horizontal edge (b, j) at b * n + j
};
FrameArrays frame_arrays(RenderScratch& scratch, int n) {
  const int nc = n + 1;
  const size_t n_corners = static_cast<size_t>(nc) * static_cast<size_t>(nc);
  const size_t n_edges = static_cast<size_t>(n) * static_cast<size_t>(nc);
  scratch.buffer.resize(2 * n_corners + 2 * n_edges + 2 * static_cast<size_t>(n));
  scratch.splits.resize(2 * n_edges);
  FrameArrays a{};
  a.cx = scratch.buffer.data();
  a.cy = a.cx + n_corners;
  a.ex = a.cy + n_corners;
  a.ey = a.ex + n_edges;
  a.tx_mid = a.ey + n_edges;
  a.ty_mid = a.tx_mid + n;
  a.sx = scratch.splits.data();
  a.sy = a.sx + n_edges;
  return a;
}

// Corners projected onto the smoothed terrain, in cell coordinates. Two fixed-point
// iterations, a whole row of corners per pass (the corners are independent, so their
// look-ups overlap).
void project_corners(const RadianceMap& m, const RadianceMap::HeightView& hv, const Vec3& r, const PinholeCamera& cam,
                     double alt, FrameArrays& w) {
  const HeightField& f = m.terrain().field();
  const int nc = cam.size + 1;
  const double inv_p = 1.0 / f.post_m;
  const double gx_max = f.cols - 1.0, gy_max = f.rows - 1.0;
  for (int b = 0; b < nc; ++b) {
    const double ty = cam.ty_edge(b);
    double* x = w.cx + static_cast<size_t>(b) * nc;
    double* y = w.cy + static_cast<size_t>(b) * nc;
    for (int a = 0; a < nc; ++a) {
      x[a] = r.x() + cam.tx_edge(a) * alt;
      y[a] = r.y() + ty * alt;
    }
    for (int it = 0; it < 2; ++it) {
      for (int a = 0; a < nc; ++a) {
        const double hz = r.z() - hv.at(x[a], y[a]);
        x[a] = r.x() + cam.tx_edge(a) * hz;
        y[a] = r.y() + ty * hz;
      }
    }
    for (int a = 0; a < nc; ++a) {
      const double gx = (x[a] - f.x0_m) * inv_p, gy = (y[a] - f.y0_m) * inv_p;
      if (!(gx >= 0.0 && gx <= gx_max && gy >= 0.0 && gy <= gy_max)) throw_outside(r, m.terrain(), x[a], y[a]);
      x[a] = gx;
      y[a] = gy;
    }
  }
}

// Each pixel integrates the axis-aligned box through the mid-points of its footprint's
// edges: neighbouring pixels share those edges, so the boxes tile the ground without
// gaps or overlaps. (The SAT's four-corner difference is exact only for boxes.)
// Pixel (i, j): x from vertical edges (i, j) and (i, j + 1), y from horizontal edges
// (i, j) [top] and (i + 1, j) [bottom]; each edge's SAT split is computed once.
void split_edges(const RadianceMap::SatView& sv, const PinholeCamera& cam, FrameArrays& w) {
  const int n = cam.size;
  const int nc = n + 1;
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < nc; ++a) {
      const size_t k = static_cast<size_t>(i) * nc + a;
      w.ex[k] = 0.5 * (w.cx[k] + w.cx[k + nc]);
      w.sx[k] = sv.locate_x(w.ex[k]);
    }
  }
  for (int b = 0; b < nc; ++b) {
    const double* row = w.cy + static_cast<size_t>(b) * nc;
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(b) * n + j;
      w.ey[k] = 0.5 * (row[j] + row[j + 1]);
      w.sy[k] = sv.locate_y(w.ey[k]);
    }
  }
  for (int j = 0; j < n; ++j) {
    w.tx_mid[j] = 0.5 * (cam.tx_edge(j) + cam.tx_edge(j + 1));
    w.ty_mid[j] = 0.5 * (cam.ty_edge(j) + cam.ty_edge(j + 1));
  }
}

// Pixel (i, j)'s radiance: the box integral of the four SAT channels, shaded for the
// direction to the camera.
inline float shade_pixel(const RadianceMap::SatView& sv, const std::array<double, 4>& mean, const FrameArrays& w, int n,
                         int i, int j) {
  const int nc = n + 1;
  const double tx = w.tx_mid[j], ty = w.ty_mid[i];
  const size_t kl = static_cast<size_t>(i) * nc + j, kt = static_cast<size_t>(i) * n + j, kb = kt + n;
  if (i + 1 < n) {
    // The texels of the next row's new (bottom) look-ups: large frames read level 0
    // from memory, and the requests overlap better when issued a row ahead.
    const RadianceMap::Texel* p0 = sv.t + w.sy[kb + n].offset + w.sx[kl + nc].offset;
    const RadianceMap::Texel* p1 = sv.t + w.sy[kb + n].offset + w.sx[kl + nc + 1].offset;
    __builtin_prefetch(p0);
    __builtin_prefetch(p0 + sv.cols);
    __builtin_prefetch(p1);
    __builtin_prefetch(p1 + sv.cols);
  }
  double s_tl[4], s_tr[4], s_bl[4], s_br[4];
  sv.bilinear(w.sx[kl], w.sy[kt], s_tl);
  sv.bilinear(w.sx[kl + 1], w.sy[kt], s_tr);
  sv.bilinear(w.sx[kl], w.sy[kb], s_bl);
  sv.bilinear(w.sx[kl + 1], w.sy[kb], s_br);
  const double area = (w.ex[kl + 1] - w.ex[kl]) * (w.ey[kt] - w.ey[kb]);
  double d[4];
  for (int c = 0; c < 4; ++c) d[c] = (s_tr[c] - s_tl[c]) - (s_br[c] - s_bl[c]) + mean[static_cast<size_t>(c)] * area;
  const double inv_len = 1.0 / std::sqrt(tx * tx + ty * ty + 1.0);
  const double vx = -tx * inv_len, vy = -ty * inv_len, vz = inv_len;
  const double value = area > 0.0 ? (d[0] + vx * d[1] + vy * d[2] + (vz - kMuRef) * d[3]) / area : 0.0;
  return static_cast<float>(std::clamp(value, 0.0, 1.0));
}

}  // namespace

void FastRenderer::render(const Vec3& r, const PinholeCamera& cam, RenderScratch& scratch, float* pixels) const {
  const RadianceMap& m = *map_;
  const int n = cam.size;
  const FootprintLevels lv = footprint_levels(m, r, cam, min_cells_per_pixel_);
  const RadianceMap::HeightView hv = m.height_view(lv.height_level);
  const RadianceMap::SatView sv = m.sat_view(lv.sat_level);
  FrameArrays w = frame_arrays(scratch, n);
  project_corners(m, hv, r, cam, lv.alt, w);
  split_edges(sv, cam, w);
  const std::array<double, 4>& mean = m.channel_means();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) pixels[static_cast<size_t>(i) * n + j] = shade_pixel(sv, mean, w, n, i, j);
  }
}

void ReferenceRenderer::render(const Vec3& r, const PinholeCamera& cam, RenderScratch&, float* pixels) const {
  const EmbreeScene& scene = terrain_->scene();
  const HeightField& f = terrain_->field();
  const int n = cam.size, s = samples_;
  const double tfar = 1e7;
  const Vec3& sun = photometry_.sun;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Rng rng(derive_seed(0x5eed, static_cast<uint64_t>(i) * 65536u + static_cast<uint64_t>(j)));
      double sum = 0.0;
      for (int sy = 0; sy < s; ++sy) {
        for (int sx = 0; sx < s; ++sx) {
          const double tx = cam.tx_edge(j + (sx + rng.uniform()) / s);
          const double ty = cam.ty_edge(i + (sy + rng.uniform()) / s);
          const Vec3 d = PinholeCamera::ray(tx, ty);
          const RayHit h = scene.intersect(r, d, 0.0, tfar);
          if (!h.hit)
            throw_outside(r, *terrain_, r.x() + tx * (r.z() - terrain_->stats().mean_m),
                          r.y() + ty * (r.z() - terrain_->stats().mean_m));
          const Vec3 p = r + h.t_m * d;
          const double mu0 = h.normal.dot(sun);
          if (mu0 <= 0.0) continue;
          if (scene.occluded(p + 0.02 * h.normal, sun, 0.0, tfar)) continue;
          sum += photometry_.radiance(
              h.normal, -d,
              f.albedo_at(std::clamp(p.x(), f.x0_m, f.x_max_m()), std::clamp(p.y(), f.y0_m, f.y_max_m())));
        }
      }
      pixels[static_cast<size_t>(i) * n + j] = static_cast<float>(std::clamp(sum / (s * s), 0.0, 1.0));
    }
  }
}

std::shared_ptr<const Renderer> make_renderer(const std::string& kind, std::shared_ptr<const Terrain> terrain,
                                              const CameraParams& params, RenderSetup* setup, int threads) {
  const Photometry ph = Photometry::from(params);
  if (kind == "reference") return std::make_shared<ReferenceRenderer>(std::move(terrain), ph, params.reference_samples);
  if (kind != "fast") throw InputError("camera.renderer: unknown renderer '" + kind + "' (known: fast, reference)");
  const auto t0 = std::chrono::steady_clock::now();
  auto map = std::make_shared<const RadianceMap>(std::move(terrain), ph, threads);
  if (setup) setup->radiance_map_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::make_shared<FastRenderer>(std::move(map));
}

}  // namespace pinpoint

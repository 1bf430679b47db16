#include "sim/camera/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "sim/rng.hpp"

namespace pinpoint {
namespace {

[[noreturn]] void throw_outside(const Vec3& r, const Terrain& t, double x, double y) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "camera at (%.1f, %.1f, %.1f) m sees ground at (%.1f, %.1f) m, outside the terrain ", r.x(), r.y(), r.z(), x, y);
  throw OutOfTerrainError(std::string(buf) + t.extent_text() + " (enlarge terrain.margin_m, or use a larger DTM)");
}

}  // namespace

void Renderer::render(const Vec3& r_cam_m, const PinholeCamera& cam, std::vector<float>& pixels) const {
  RenderScratch s;
  pixels.resize(static_cast<size_t>(cam.size) * static_cast<size_t>(cam.size));
  render(r_cam_m, cam, s, pixels.data());
}

void FastRenderer::render(const Vec3& r, const PinholeCamera& cam, RenderScratch& scratch, float* pixels) const {
  const RadianceMap& m = *map_;
  const HeightField& f = m.terrain().field();
  const int n = cam.size;
  const int nc = n + 1;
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
  const double pixel_m = alt * k / n;
  const int level = std::clamp(static_cast<int>(std::lround(std::log2(std::max(pixel_m * inv_p, 1.0)))), 0, top);

  // Corners projected onto the smoothed terrain: cell coordinates (gx, gy) each.
  scratch.buffer.resize(static_cast<size_t>(nc) * static_cast<size_t>(nc) * 2);
  double* cbuf = scratch.buffer.data();
  const double gx_max = f.cols - 1.0, gy_max = f.rows - 1.0;
  for (int b = 0; b < nc; ++b) {
    const double ty = cam.ty_edge(b);
    for (int a = 0; a < nc; ++a) {
      const double tx = cam.tx_edge(a);
      double x = r.x() + tx * alt, y = r.y() + ty * alt;
      for (int it = 0; it < 2; ++it) {
        const double hz = r.z() - m.height_at_level(level, x, y);
        x = r.x() + tx * hz;
        y = r.y() + ty * hz;
      }
      double* c = cbuf + (static_cast<size_t>(b) * nc + a) * 2;
      c[0] = (x - f.x0_m) * inv_p;
      c[1] = (y - f.y0_m) * inv_p;
      if (!(c[0] >= 0.0 && c[0] <= gx_max && c[1] >= 0.0 && c[1] <= gy_max)) throw_outside(r, m.terrain(), x, y);
    }
  }
  // Each pixel integrates the axis-aligned box through the mid-points of its footprint's
  // edges: neighbouring pixels share those edges, so the boxes tile the ground without
  // gaps or overlaps. (The SAT's four-corner difference is exact only for boxes.)
  for (int i = 0; i < n; ++i) {
    const double ty = 0.5 * (cam.ty_edge(i) + cam.ty_edge(i + 1));
    for (int j = 0; j < n; ++j) {
      const double tx = 0.5 * (cam.tx_edge(j) + cam.tx_edge(j + 1));
      const double* tl = cbuf + (static_cast<size_t>(i) * nc + j) * 2;
      const double* tr = tl + 2;
      const double* bl = tl + static_cast<size_t>(nc) * 2;
      const double* br = bl + 2;
      const double xl = 0.5 * (tl[0] + bl[0]), xr = 0.5 * (tr[0] + br[0]);
      const double yt = 0.5 * (tl[1] + tr[1]), yb = 0.5 * (bl[1] + br[1]);
      double s_tl[4], s_tr[4], s_bl[4], s_br[4];
      m.sat_at(xl, yt, s_tl);
      m.sat_at(xr, yt, s_tr);
      m.sat_at(xl, yb, s_bl);
      m.sat_at(xr, yb, s_br);
      double d[4];
      for (int c = 0; c < 4; ++c) d[c] = s_tr[c] - s_tl[c] - s_br[c] + s_bl[c];
      const double area = (xr - xl) * (yt - yb);
      const double inv_len = 1.0 / std::sqrt(tx * tx + ty * ty + 1.0);
      const double vx = -tx * inv_len, vy = -ty * inv_len, vz = inv_len;
      const double value = area > 0.0 ? (d[0] + vx * d[1] + vy * d[2] + (vz - kMuRef) * d[3]) / area : 0.0;
      pixels[static_cast<size_t>(i) * n + j] = static_cast<float>(std::clamp(value, 0.0, 1.0));
    }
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
          if (!h.hit) throw_outside(r, *terrain_, r.x() + tx * (r.z() - terrain_->stats().mean_m), r.y() + ty * (r.z() - terrain_->stats().mean_m));
          const Vec3 p = r + h.t_m * d;
          const double mu0 = h.normal.dot(sun);
          if (mu0 <= 0.0) continue;
          if (scene.occluded(p + 0.02 * h.normal, sun, 0.0, tfar)) continue;
          sum += photometry_.radiance(h.normal, -d, f.albedo_at(std::clamp(p.x(), f.x0_m, f.x_max_m()), std::clamp(p.y(), f.y0_m, f.y_max_m())));
        }
      }
      pixels[static_cast<size_t>(i) * n + j] = static_cast<float>(std::clamp(sum / (s * s), 0.0, 1.0));
    }
  }
}

std::shared_ptr<const Renderer> make_renderer(const std::string& kind, std::shared_ptr<const Terrain> terrain, const CameraParams& params,
                                              RenderSetup* setup, int threads) {
  const Photometry ph = Photometry::from(params);
  if (kind == "reference") return std::make_shared<ReferenceRenderer>(std::move(terrain), ph, params.reference_samples);
  if (kind != "fast") throw InputError("camera.renderer: unknown renderer '" + kind + "' (known: fast, reference)");
  const auto t0 = std::chrono::steady_clock::now();
  auto map = std::make_shared<const RadianceMap>(std::move(terrain), ph, threads);
  if (setup) setup->radiance_map_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::make_shared<FastRenderer>(std::move(map));
}

}  // namespace pinpoint

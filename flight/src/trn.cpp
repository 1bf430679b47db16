// The embedded map matcher (trn.hpp): map checks, the frame's orthorectification, the
// correlation search, the sub-pixel fit and the fix's covariance.
#include "pinpoint/flight/trn.hpp"

#include <cstring>

#include "pinpoint/flight/context.hpp"
#include "pinpoint/flight/crc32.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::flight {
namespace {

constexpr int kRefineIterations = 3;
constexpr float kInvCode = 1.0f / 255.0f;

bool positive(float v) { return finite_f32(v) && v > 0.0f; }
float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
float absf(float v) { return v < 0.0f ? -v : v; }
int floor_int(float v) {
  const int i = static_cast<int>(v);
  return static_cast<float>(i) > v ? i - 1 : i;
}
int round_int(float v) { return floor_int(v + 0.5f); }

float radiance_at(const TrnMapBlob& m, const TrnMapLevel& lv, int p, int q) {
  return static_cast<float>(m.radiance[lv.offset + static_cast<std::uint32_t>(p) * lv.cols +
                                       static_cast<std::uint32_t>(q)]) *
         kInvCode;
}

bool level_geometry_ok(const TrnMapLevel& lv) {
  return positive(lv.res_m) && finite_f32(lv.x0_m) && finite_f32(lv.y0_m) &&
         absf(lv.x0_m) < 1.0e7f && absf(lv.y0_m) < 1.0e7f && lv.cols >= 2u && lv.rows >= 2u &&
         lv.cols <= 65536u && lv.rows <= 65536u;
}

}  // namespace

namespace {
// The CRC over a word as its little-endian bytes (the same value on either byte order).
std::uint32_t crc_u32(std::uint32_t v, std::uint32_t crc) {
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8u),
                             static_cast<std::uint8_t>(v >> 16u),
                             static_cast<std::uint8_t>(v >> 24u)};
  return crc32(b, 4, crc);
}
std::uint32_t crc_f32(float v, std::uint32_t crc) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return crc_u32(u, crc);
}
}  // namespace

std::uint32_t trn_map_crc(const TrnMapBlob& m) {
  std::uint32_t c = crc_u32(m.magic, 0u);
  c = crc_u32(m.version, c);
  c = crc_u32(m.levels, c);
  c = crc_u32(m.reserved, c);
  for (const TrnMapLevel& lv : m.level) {
    c = crc_f32(lv.res_m, c);
    c = crc_f32(lv.x0_m, c);
    c = crc_f32(lv.y0_m, c);
    c = crc_u32(lv.cols, c);
    c = crc_u32(lv.rows, c);
    c = crc_u32(lv.offset, c);
    c = crc_f32(lv.height_base_m, c);
    c = crc_f32(lv.height_step_m, c);
  }
  c = crc32(m.radiance, sizeof m.radiance, c);
  return crc32(m.height, sizeof m.height, c);
}

TrnMapStatus trn_map_valid(const TrnMapBlob& m) {
  if (m.magic != kTrnMapMagic) {
    return TrnMapStatus::kMagic;
  }
  if (m.version != kTrnMapVersion) {
    return TrnMapStatus::kVersion;
  }
  if (m.levels < 1u || m.levels > static_cast<std::uint32_t>(kTrnMaxLevels)) {
    return TrnMapStatus::kLevels;
  }
  for (std::uint32_t l = 0; l < m.levels; ++l) {
    const TrnMapLevel& lv = m.level[l];
    if (!level_geometry_ok(lv)) {
      return TrnMapStatus::kGeometry;
    }
    if (l > 0u && lv.res_m != 2.0f * m.level[l - 1u].res_m) {
      return TrnMapStatus::kGeometry;
    }
    const std::uint64_t end = std::uint64_t{lv.offset} + std::uint64_t{lv.cols} * lv.rows;
    if (end > static_cast<std::uint64_t>(kTrnMapCapacity)) {
      return TrnMapStatus::kCapacity;
    }
    if (!finite_f32(lv.height_base_m) || !finite_f32(lv.height_step_m) ||
        absf(lv.height_base_m) > 1.0e6f || absf(lv.height_step_m) > 1.0e4f) {
      return TrnMapStatus::kHeightRange;
    }
  }
  return trn_map_crc(m) == m.crc ? TrnMapStatus::kOk : TrnMapStatus::kCrc;
}

bool trn_config_valid(const TrnConfig& c) {
  return positive(c.camera_k) && c.camera_k < 10.0f && positive(c.search_sigmas) &&
         c.search_sigmas <= 10.0f && finite_f32(c.min_peak) && c.min_peak > 0.0f &&
         c.min_peak < 1.0f && positive(c.min_contrast) && positive(c.fix_sigma_scale) &&
         c.fix_sigma_scale <= 100.0f && positive(c.fix_sigma_floor_px) &&
         c.fix_sigma_floor_px <= 10.0f;
}

float trn_ground_z(const TrnMapBlob& m, int l, float x_m, float y_m) {
  const TrnMapLevel& lv = m.level[l];
  const float u = clampf((x_m - lv.x0_m) / lv.res_m - 0.5f, 0.0f, static_cast<float>(lv.cols - 1u));
  const float v = clampf((y_m - lv.y0_m) / lv.res_m - 0.5f, 0.0f, static_cast<float>(lv.rows - 1u));
  const int q =
      floor_int(u) < static_cast<int>(lv.cols) - 1 ? floor_int(u) : static_cast<int>(lv.cols) - 2;
  const int p =
      floor_int(v) < static_cast<int>(lv.rows) - 1 ? floor_int(v) : static_cast<int>(lv.rows) - 2;
  const float fu = u - static_cast<float>(q);
  const float fv = v - static_cast<float>(p);
  const std::uint8_t* h = m.height + lv.offset;
  const auto at = [&](int pp, int qq) {
    return static_cast<float>(
        h[static_cast<std::uint32_t>(pp) * lv.cols + static_cast<std::uint32_t>(qq)]);
  };
  const float code = (1.0f - fv) * ((1.0f - fu) * at(p, q) + fu * at(p, q + 1)) +
                     fv * ((1.0f - fu) * at(p + 1, q) + fu * at(p + 1, q + 1));
  return lv.height_base_m + lv.height_step_m * code;
}

bool trn_level_holds(const TrnMapBlob& m, int l, float x_m, float y_m) {
  const TrnMapLevel& lv = m.level[l];
  const float u = (x_m - lv.x0_m) / lv.res_m;
  const float v = (y_m - lv.y0_m) / lv.res_m;
  return u >= 0.0f && v >= 0.0f && u <= static_cast<float>(lv.cols) &&
         v <= static_cast<float>(lv.rows);
}

int trn_coarse_level(const TrnMapBlob& m, float x_m, float y_m) {
  for (int l = static_cast<int>(m.levels) - 1; l >= 0; --l) {
    if (trn_level_holds(m, l, x_m, y_m)) {
      return l;
    }
  }
  return -1;
}

int trn_fine_level(const TrnMapBlob& m, float x_m, float y_m) {
  for (int l = 0; l < static_cast<int>(m.levels); ++l) {
    if (trn_level_holds(m, l, x_m, y_m)) {
      return l;
    }
  }
  return -1;
}

namespace {

// Low-pass of variance var [pixels^2] on a w x h plane in place: passes of the 3-tap kernel
// (e, 1 - 2e, e), each of variance 2e <= 1/2, replicated edges, rows then columns. A
// symmetric kernel keeps the plane centred; no exponential is taken.
// One pass of the kernel along n values `stride` apart, through the line buffer.
void smooth_line(float* p, int n, int stride, float e, float c, float* line) {
  for (int i = 0; i < n; ++i) {
    line[i] = p[static_cast<std::ptrdiff_t>(i) * stride];
  }
  for (int i = 0; i < n; ++i) {
    const float lo = line[i > 0 ? i - 1 : 0];
    const float hi = line[i + 1 < n ? i + 1 : n - 1];
    p[static_cast<std::ptrdiff_t>(i) * stride] = e * lo + c * line[i] + e * hi;
  }
}

void low_pass(float* plane, int w, int h, float var, float* line) {
  int passes = 1;
  while (passes < kTrnMaxBlurPasses && var / static_cast<float>(passes) > 0.5f) {
    ++passes;
  }
  const float e = clampf(0.5f * var / static_cast<float>(passes), 0.0f, 0.25f);
  const float c = 1.0f - 2.0f * e;
  for (int k = 0; k < passes; ++k) {
    for (int y = 0; y < h; ++y) {
      smooth_line(plane + static_cast<std::ptrdiff_t>(y) * w, w, 1, e, c, line);
    }
    for (int x = 0; x < w; ++x) {
      smooth_line(plane + x, h, w, e, c, line);
    }
  }
}

// Bilinear sample of the N x N frame at (fx, fy) [pixel centres at integers], replicated edges.
float sample_frame(const float* f, float fx, float fy) {
  const auto hi = static_cast<float>(kImageSize - 1);
  const float x = clampf(fx, 0.0f, hi);
  const float y = clampf(fy, 0.0f, hi);
  const int x0 = floor_int(x) < kImageSize - 1 ? floor_int(x) : kImageSize - 2;
  const int y0 = floor_int(y) < kImageSize - 1 ? floor_int(y) : kImageSize - 2;
  const float ax = x - static_cast<float>(x0);
  const float ay = y - static_cast<float>(y0);
  const float* r0 = f + static_cast<std::ptrdiff_t>(y0) * kImageSize + x0;
  const float* r1 = r0 + kImageSize;
  return (1.0f - ay) * ((1.0f - ax) * r0[0] + ax * r0[1]) + ay * ((1.0f - ax) * r1[0] + ax * r1[1]);
}

// The search geometry on one level.
struct Placement {
  int level;
  float res;
  float a;     // map pixel / frame pixel (ground)
  int tm;      // template side
  int w;       // search half-width
  int q0, p0;  // window corner, level pixels
};

bool place_on_level(const TrnMapBlob& m, int l, float s_f, float radius, float px, float py,
                    Placement& out) {
  const TrnMapLevel& lv = m.level[l];
  const float a = lv.res_m / s_f;
  const float tmf = static_cast<float>(kImageSize) / a + 1.0e-6f;
  if (!(tmf < static_cast<float>(kTrnMaxTemplate + 1))) {
    return false;
  }
  const int tm = floor_int(tmf);
  const float wf = radius / lv.res_m;
  if (!(wf < static_cast<float>(kTrnMaxSearch))) {
    return false;
  }
  int w = floor_int(wf) + 1;
  w = (static_cast<float>(w - 1) < wf ? w + 1 : w);  // ceil(wf) + 1
  w = w < 2 ? 2 : w;
  // The correlation's cost (template pixels x placements) within the step's budget.
  if (w > kTrnMaxSearch || tm * tm * (2 * w + 1) * (2 * w + 1) > kTrnMaxCorrelation) {
    return false;
  }
  const float half = 0.5f * static_cast<float>(tm);
  const int q0 = round_int((px - lv.x0_m) / lv.res_m - half) - w;
  const int p0 = round_int((py - lv.y0_m) / lv.res_m - half) - w;
  const int side = tm + 2 * w;
  if (q0 < 0 || p0 < 0 || q0 + side > static_cast<int>(lv.cols) ||
      p0 + side > static_cast<int>(lv.rows)) {
    return false;
  }
  out = Placement{l, lv.res_m, a, tm, w, q0, p0};
  return true;
}

// The finest level whose template fits and whose window lies on it; false when none
// does, or the template would be under kTrnMinTemplate pixels.
bool choose_level(const TrnMapBlob& m, float s_f, float radius, float px, float py,
                  Placement& out) {
  for (int l = 0; l < static_cast<int>(m.levels); ++l) {
    if (static_cast<float>(kImageSize) * s_f <
        static_cast<float>(kTrnMinTemplate) * m.level[l].res_m) {
      return false;
    }
    if (place_on_level(m, l, s_f, radius, px, py, out)) {
      return true;
    }
  }
  return false;
}

// Template: the (low-passed) frame orthorectified onto the level's pixels around the
// prediction; zero mean. Returns the template's sum of squares.
float orthorectify(const TrnMapBlob& m, const TrnConfig& c, const Placement& pl, float px, float py,
                   float cam_z, TrnScratch& s) {
  const float half = 0.5f * static_cast<float>(pl.tm);
  const float nk = static_cast<float>(kImageSize) / c.camera_k;
  const float centre = 0.5f * static_cast<float>(kImageSize) - 0.5f;
  float sum = 0.0f;
  for (int v = 0; v < pl.tm; ++v) {
    const float dy = (static_cast<float>(v) + 0.5f - half) * pl.res;
    for (int u = 0; u < pl.tm; ++u) {
      const float dx = (static_cast<float>(u) + 0.5f - half) * pl.res;
      const float depth_raw = cam_z - trn_ground_z(m, pl.level, px + dx, py + dy);
      const float depth = depth_raw > 1.0f ? depth_raw : 1.0f;
      const float t = sample_frame(s.frame, dx / depth * nk + centre, centre - dy / depth * nk);
      s.templ[v * pl.tm + u] = t;
      sum += t;
    }
  }
  const int n = pl.tm * pl.tm;
  const float mean = sum / static_cast<float>(n);
  float ss = 0.0f;
  for (int i = 0; i < n; ++i) {
    s.templ[i] -= mean;
    ss += s.templ[i] * s.templ[i];
  }
  return ss;
}

// The search window (side x side level pixels from (q0, p0)), low-passed to the frame's
// pixel when that is the coarser, and centred on its mean. Returns its variance.
float fill_window(const TrnMapBlob& m, const Placement& pl, TrnScratch& s) {
  const TrnMapLevel& lv = m.level[pl.level];
  const int side = pl.tm + 2 * pl.w;
  float sum = 0.0f;
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      const float v = radiance_at(m, lv, pl.p0 + j, pl.q0 + i);
      s.window[j * side + i] = v;
      sum += v;
    }
  }
  const int n = side * side;
  const float mean = sum / static_cast<float>(n);
  for (int i = 0; i < n; ++i) {
    s.window[i] -= mean;
  }
  if (1.0f / pl.a > 1.5f) {
    // The template carries the frame pixel's blur (a box of 1 / a map pixels, then the
    // bilinear resampling): give the map about the same.
    const float sd = 0.3f / pl.a;
    low_pass(s.window, side, side, sd * sd, s.line);
  }
  float ss = 0.0f;
  for (int i = 0; i < n; ++i) {
    ss += s.window[i] * s.window[i];
  }
  return ss / static_cast<float>(n);
}

// Sums of one placement (ox, oy): template x map, map, map^2.
void placement_sums(const TrnScratch& s, int tm, int side, int ox, int oy, float& tm_sum,
                    float& m_sum, float& mm_sum) {
  float a = 0.0f;
  float b = 0.0f;
  float q = 0.0f;
  for (int v = 0; v < tm; ++v) {
    const float* t = s.templ + static_cast<std::ptrdiff_t>(v) * tm;
    const float* w = s.window + static_cast<std::ptrdiff_t>(oy + v) * side + ox;
    for (int u = 0; u < tm; ++u) {
      a += t[u] * w[u];
      b += w[u];
      q += w[u] * w[u];
    }
  }
  tm_sum = a;
  m_sum = b;
  mm_sum = q;
}

// Sum of template x window at placement (ox, oy).
float template_dot(const TrnScratch& s, int tm, int side, int ox, int oy) {
  float a = 0.0f;
  for (int v = 0; v < tm; ++v) {
    const float* t = s.templ + static_cast<std::ptrdiff_t>(v) * tm;
    const float* w = s.window + static_cast<std::ptrdiff_t>(oy + v) * side + ox;
    for (int u = 0; u < tm; ++u) {
      a += t[u] * w[u];
    }
  }
  return a;
}

// The column sums one row down: the row at `out` leaves, the row at `in` enters.
void slide_columns(TrnScratch& s, int side, int out, int in) {
  for (int c = 0; c < side; ++c) {
    const float o = s.window[out + c];
    const float i = s.window[in + c];
    s.col_sum[c] += i - o;
    s.col_sq[c] += i * i - o * o;
  }
}

// The signed square of the correlation coefficient at every placement (the template's
// sum of squares tss > 0); returns the best placement's index.
int score_placements(TrnScratch& s, const Placement& pl, float tss) {
  const int side = pl.tm + 2 * pl.w;
  const int np = 2 * pl.w + 1;
  const auto n = static_cast<float>(pl.tm * pl.tm);
  // The window's sums under each placement from column sums over the template's rows,
  // slid down a row at a time (the template-free part of the coefficient).
  for (int c = 0; c < side; ++c) {
    s.col_sum[c] = 0.0f;
    s.col_sq[c] = 0.0f;
    for (int r = 0; r < pl.tm; ++r) {
      const float v = s.window[r * side + c];
      s.col_sum[c] += v;
      s.col_sq[c] += v * v;
    }
  }
  int best = 0;
  for (int oy = 0; oy < np; ++oy) {
    if (oy > 0) {
      slide_columns(s, side, (oy - 1) * side, (oy + pl.tm - 1) * side);
    }
    for (int ox = 0; ox < np; ++ox) {
      const float num = template_dot(s, pl.tm, side, ox, oy);
      float ms = 0.0f;
      float mms = 0.0f;
      for (int c = ox; c < ox + pl.tm; ++c) {
        ms += s.col_sum[c];
        mms += s.col_sq[c];
      }
      const float var = mms - ms * ms / n;
      const float sc = var > 0.0f ? num * absf(num) / (tss * var) : -1.0f;
      s.score[oy * np + ox] = sc;
      if (sc > s.score[best]) {
        best = oy * np + ox;
      }
    }
  }
  return best;
}

// The correlation coefficient at placement (ox, oy).
float rho_at(const TrnScratch& s, const Placement& pl, float tss, int ox, int oy) {
  const int side = pl.tm + 2 * pl.w;
  const auto n = static_cast<float>(pl.tm * pl.tm);
  float num = 0.0f;
  float ms = 0.0f;
  float mms = 0.0f;
  placement_sums(s, pl.tm, side, ox, oy, num, ms, mms);
  const float var = mms - ms * ms / n;
  if (!(var > 0.0f)) {
    return -1.0f;
  }
  return num / static_cast<float>(sqrt_newton(static_cast<double>(tss) * static_cast<double>(var)));
}

// Solves the 4 x 4 system A x = b by Gaussian elimination with partial pivoting; false
// when singular.
bool solve4(double A[4][4], double b[4], double x[4]) {
  for (int k = 0; k < 4; ++k) {
    int piv = k;
    for (int i = k + 1; i < 4; ++i) {
      if ((A[i][k] < 0 ? -A[i][k] : A[i][k]) > (A[piv][k] < 0 ? -A[piv][k] : A[piv][k])) {
        piv = i;
      }
    }
    if (!(A[piv][k] != 0.0)) {
      return false;
    }
    for (int j = 0; j < 4; ++j) {
      const double t = A[k][j];
      A[k][j] = A[piv][j];
      A[piv][j] = t;
    }
    const double tb = b[k];
    b[k] = b[piv];
    b[piv] = tb;
    for (int i = k + 1; i < 4; ++i) {
      const double f = A[i][k] / A[k][k];
      for (int j = k; j < 4; ++j) {
        A[i][j] -= f * A[k][j];
      }
      b[i] -= f * b[k];
    }
  }
  for (int k = 3; k >= 0; --k) {
    double v = b[k];
    for (int j = k + 1; j < 4; ++j) {
      v -= A[k][j] * x[j];
    }
    x[k] = v / A[k][k];
  }
  return true;
}

// The window bilinearly interpolated at the fractional offset (fx, fy) of placement
// (ox, oy), one pixel of border (so its central differences are the interpolated
// gradients).
void interpolate_patch(TrnScratch& s, int side, int tm, int ox, int oy, float fx, float fy) {
  const float w00 = (1.0f - fx) * (1.0f - fy);
  const float w01 = fx * (1.0f - fy);
  const float w10 = (1.0f - fx) * fy;
  const float w11 = fx * fy;
  const int ps = tm + 2;
  for (int j = 0; j < ps; ++j) {
    const float* q0 = s.window + static_cast<std::ptrdiff_t>(oy + j - 1) * side + ox - 1;
    const float* q1 = q0 + side;
    for (int i = 0; i < ps; ++i) {
      s.patch[j * ps + i] = w00 * q0[i] + w01 * q0[i + 1] + w10 * q1[i] + w11 * q1[i + 1];
    }
  }
}

// One Gauss-Newton step of t = alpha (m + g . d) + beta: the normal equations of
// [m, gx, gy, 1] give (alpha, alpha d, beta). False when singular or the gain vanishes.
bool gauss_newton_step(const TrnScratch& s, int tm, float& ddx, float& ddy) {
  const int ps = tm + 2;
  double A[4][4] = {};
  double b[4] = {};
  for (int v = 0; v < tm; ++v) {
    const float* pm = s.patch + static_cast<std::ptrdiff_t>(v) * ps + 1;
    const float* p0 = pm + ps;
    const float* p1 = p0 + ps;
    const float* t = s.templ + static_cast<std::ptrdiff_t>(v) * tm;
    for (int u = 0; u < tm; ++u) {
      const double r[4] = {p0[u], 0.5 * (static_cast<double>(p0[u + 1]) - p0[u - 1]),
                           0.5 * (static_cast<double>(p1[u]) - pm[u]), 1.0};
      for (int i = 0; i < 4; ++i) {
        for (int j = i; j < 4; ++j) {
          A[i][j] += r[i] * r[j];
        }
        b[i] += r[i] * t[u];
      }
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < i; ++j) {
      A[i][j] = A[j][i];
    }
  }
  double x[4] = {};
  if (!solve4(A, b, x) || !((x[0] < 0 ? -x[0] : x[0]) > 1e-9)) {
    return false;
  }
  ddx = static_cast<float>(x[1] / x[0]);
  ddy = static_cast<float>(x[2] / x[0]);
  return finite_f32(ddx) && finite_f32(ddy);
}

// Gauss-Newton refinement of the placement (ix + dx, iy + dy); keeps the parabola's
// answer when an iteration leaves +-1 pixel or the patch would leave the window.
void refine(TrnScratch& s, const Placement& pl, int ix, int iy, float& dx, float& dy) {
  const int side = pl.tm + 2 * pl.w;
  float px = dx;
  float py = dy;
  for (int it = 0; it < kRefineIterations; ++it) {
    const int ox = ix + floor_int(px);
    const int oy = iy + floor_int(py);
    if (ox < 1 || oy < 1 || ox + pl.tm + 1 >= side || oy + pl.tm + 1 >= side) {
      return;
    }
    interpolate_patch(s, side, pl.tm, ox, oy, px - static_cast<float>(floor_int(px)),
                      py - static_cast<float>(floor_int(py)));
    float ddx = 0.0f;
    float ddy = 0.0f;
    if (!gauss_newton_step(s, pl.tm, ddx, ddy)) {
      return;
    }
    px += ddx;
    py += ddy;
    if (absf(px) > 1.0f || absf(py) > 1.0f) {
      return;
    }
    if (absf(ddx) < 1.0e-3f && absf(ddy) < 1.0e-3f) {
      break;
    }
  }
  dx = px;
  dy = py;
}

TrnFix no_fix(std::uint32_t reason, int level) {
  TrnFix f{};
  f.reason = reason;
  f.level = level;
  return f;
}

// The fix from the integer peak (ix, iy): curvature, sub-pixel fit and covariance.
TrnFix peak_fix(TrnScratch& s, const TrnMapBlob& m, const TrnConfig& c, const Placement& pl,
                float tss, int ix, int iy) {
  float r[3][3];
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      r[j][i] = rho_at(s, pl, tss, ix + i - 1, iy + j - 1);
    }
  }
  const float peak = r[1][1];
  if (!(peak >= c.min_peak)) {
    return no_fix(kTrnWeakPeak, pl.level);
  }
  const float hxx = r[1][2] - 2.0f * peak + r[1][0];
  const float hyy = r[2][1] - 2.0f * peak + r[0][1];
  const float hxy = 0.25f * (r[2][2] - r[0][2] - r[2][0] + r[0][0]);
  const float det = hxx * hyy - hxy * hxy;  // of -H as of H (2 x 2)
  if (!(-hxx > 0.0f && -hyy > 0.0f && det > 0.0f)) {
    return no_fix(kTrnFlatPeak, pl.level);
  }
  float dx = clampf(0.5f * (r[1][0] - r[1][2]) / hxx, -0.5f, 0.5f);
  float dy = clampf(0.5f * (r[0][1] - r[2][1]) / hyy, -0.5f, 0.5f);
  refine(s, pl, ix, iy, dx, dy);
  const TrnMapLevel& lv = m.level[pl.level];
  const float half = 0.5f * static_cast<float>(pl.tm);
  TrnFix f{};
  f.valid = true;
  f.reason = kTrnFixed;
  f.level = pl.level;
  f.peak = peak;
  f.x_m = lv.x0_m + (static_cast<float>(pl.q0 + ix) + dx + half) * pl.res;
  f.y_m = lv.y0_m + (static_cast<float>(pl.p0 + iy) + dy + half) * pl.res;
  // (-H)^-1 = [[-hyy, hxy], [hxy, -hxx]] / det; independent pixels: the frame's or the
  // template's, the fewer.
  const auto n_t = static_cast<float>(pl.tm * pl.tm);
  const float n_ind =
      n_t < static_cast<float>(kImagePixels) ? n_t : static_cast<float>(kImagePixels);
  const float one_minus = 1.0f - peak > 1.0e-6f ? 1.0f - peak : 1.0e-6f;
  const float k = c.fix_sigma_scale * c.fix_sigma_scale * one_minus / n_ind / det * pl.res * pl.res;
  const float floor = c.fix_sigma_floor_px * c.fix_sigma_floor_px * pl.res * pl.res;
  f.cov_xx = k * -hyy + floor;
  f.cov_xy = k * hxy;
  f.cov_yy = k * -hxx + floor;
  return f;
}

}  // namespace

TrnFix trn_locate(const TrnMapBlob& m, const TrnConfig& c, const float* pixels, float pred_x,
                  float pred_y, float var_x, float var_y, float cam_z_m, TrnScratch& s) {
  const int coarse = trn_coarse_level(m, pred_x, pred_y);
  if (coarse < 0) {
    return no_fix(kTrnNoLevel, -1);
  }
  const float height = cam_z_m - trn_ground_z(m, coarse, pred_x, pred_y);
  if (!(height > 1.0f)) {
    return no_fix(kTrnBelowGround, -1);
  }
  const float s_f = c.camera_k * height / static_cast<float>(kImageSize);
  const float var = var_x > var_y ? var_x : var_y;
  const float radius = c.search_sigmas * static_cast<float>(sqrt_newton(static_cast<double>(var)));
  Placement pl{};
  if (!choose_level(m, s_f, radius, pred_x, pred_y, pl)) {
    return no_fix(kTrnNoLevel, -1);
  }
  for (int i = 0; i < kImagePixels; ++i) {
    s.frame[i] = pixels[i];
  }
  if (pl.a > 1.2f) {
    // The map pixels are box means of about a frame pixels: low-pass the frame to them
    // (a box of a pixels has variance a^2 / 12).
    low_pass(s.frame, kImageSize, kImageSize, pl.a * pl.a / 12.0f, s.line);
  }
  const float tss = orthorectify(m, c, pl, pred_x, pred_y, cam_z_m, s);
  const auto n_t = static_cast<float>(pl.tm * pl.tm);
  if (!(tss / n_t >= c.min_contrast * c.min_contrast)) {
    return no_fix(kTrnFlatFrame, pl.level);
  }
  if (!(fill_window(m, pl, s) >= c.min_contrast * c.min_contrast)) {
    return no_fix(kTrnFlatMap, pl.level);
  }
  const int best = score_placements(s, pl, tss);
  const int np = 2 * pl.w + 1;
  const int ix = best % np;
  const int iy = best / np;
  if (ix < 1 || iy < 1 || ix > np - 2 || iy > np - 2) {
    return no_fix(kTrnEdgePeak, pl.level);
  }
  return peak_fix(s, m, c, pl, tss, ix, iy);
}

}  // namespace pinpoint::flight

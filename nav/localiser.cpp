#include "nav/localiser.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Cholesky>
#include <opencv2/imgproc.hpp>

namespace pinpoint::nav {

int footprint_level(const ReferenceMap& map, const PinholeCamera& cam, double height_m) {
  const double cells = 0.25 * cam.k() * std::max(height_m, 1.0) / map.level(0).res_m;
  return std::clamp(static_cast<int>(std::floor(std::log2(std::max(cells, 1.0)))), 0, map.radiance().levels() - 1);
}

Localiser::Localiser(std::shared_ptr<const ReferenceMap> map, const PinholeCamera& camera, const NavParams& params)
    : map_(std::move(map)), camera_(camera), p_(params) {
  // One core per localisation: the callers run one episode per worker thread, and
  // OpenCV's own pool would oversubscribe them (and hide its threads' time from the
  // per-frame benchmark). Process-wide, idempotent.
  cv::setNumThreads(0);
}

namespace {
// Map level: floor(log2(frame pixel / post) + bias); 0: the finest level not finer than the frame.
constexpr int kRefineIterations = 4;
Fix no_fix(const char* reason, int level, double res) {
  Fix f;
  f.reason = reason;
  f.level = level;
  f.map_res_m = res;
  return f;
}
}  // namespace

namespace {
// The map bilinearly interpolated at the fractional offset (fx, fy) of placement (ox, oy),
// one pixel of border: its central differences are the interpolated gradients
// (interpolation is linear), so each pixel costs one interpolation instead of five.
void interpolate_patch(const cv::Mat& search, int ox, int oy, double fx, double fy, int tm,
                       std::vector<double>& patch) {
  const double w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  const int ps = tm + 2;
  patch.resize(static_cast<size_t>(ps) * ps);
  for (int j = 0; j < ps; ++j) {
    const float* q0 = search.ptr<float>(oy + j - 1) + ox - 1;
    const float* q1 = search.ptr<float>(oy + j) + ox - 1;
    double* out = patch.data() + static_cast<size_t>(j) * ps;
    for (int i = 0; i < ps; ++i) out[i] = w00 * q0[i] + w01 * q0[i + 1] + w10 * q1[i] + w11 * q1[i + 1];
  }
}

// One Gauss-Newton step: the model t = alpha (m + g . d) + beta is linear in
// (alpha, alpha d, beta), so the 4 x 4 normal equations of [m, gx, gy, 1] give d.
// False when the system is singular or the gain vanishes.
bool gauss_newton_step(const cv::Mat& templ, const std::vector<double>& patch, double& ddx, double& ddy) {
  const int tm = templ.rows, ps = tm + 2;
  double sm = 0, smm = 0, sgx = 0, sgy = 0, sxx = 0, sxy = 0, syy = 0, stm = 0, stgx = 0, stgy = 0, smgx = 0, smgy = 0,
         st = 0;
  for (int v = 0; v < tm; ++v) {
    const float* t = templ.ptr<float>(v);
    const double* pm = patch.data() + static_cast<size_t>(v) * ps + 1;
    const double* p0 = pm + ps;
    const double* p1 = p0 + ps;
    for (int u = 0; u < tm; ++u) {
      const double m = p0[u];
      const double gx = 0.5 * (p0[u + 1] - p0[u - 1]);
      const double gy = 0.5 * (p1[u] - pm[u]);
      const double tv = t[u];
      sm += m;
      smm += m * m;
      sgx += gx;
      sgy += gy;
      sxx += gx * gx;
      sxy += gx * gy;
      syy += gy * gy;
      st += tv;
      stm += tv * m;
      stgx += tv * gx;
      stgy += tv * gy;
      smgx += m * gx;
      smgy += m * gy;
    }
  }
  const double np = static_cast<double>(tm) * tm;
  Eigen::Matrix4d A;
  A << smm, smgx, smgy, sm, smgx, sxx, sxy, sgx, smgy, sxy, syy, sgy, sm, sgx, sgy, np;
  const Eigen::Vector4d b(stm, stgx, stgy, st);
  const Eigen::Vector4d sol = A.ldlt().solve(b);
  if (!sol.allFinite() || !(std::abs(sol(0)) > 1e-9)) return false;
  ddx = sol(1) / sol(0);
  ddy = sol(2) / sol(0);
  return true;
}
}  // namespace

// Gauss-Newton (Lucas-Kanade) refinement of the placement (ix + dx, iy + dy) of the
// template in `search`, with gain and offset free (the NCC's invariances): the parabola
// through the correlation's neighbours is biased towards whole pixels ("pixel
// locking", up to a quarter of a pixel when a frame pixel spans about one map pixel);
// this is not. The map and its central-difference gradients are sampled bilinearly at the
// common fractional offset. Keeps the parabola's answer if an iteration leaves +-1 pixel.
void Localiser::refine(const cv::Mat& search, int ix, int iy, double& dx, double& dy) {
  const int tm = templ_.rows;
  cv::Scalar tmean, tstd;
  cv::meanStdDev(templ_, tmean, tstd);
  if (!(tstd[0] > 0.0)) return;
  double px = dx, py = dy;
  for (int it = 0; it < kRefineIterations; ++it) {
    const int ox = ix + static_cast<int>(std::floor(px)), oy = iy + static_cast<int>(std::floor(py));
    if (ox < 1 || oy < 1 || ox + tm + 1 >= search.cols || oy + tm + 1 >= search.rows) return;
    interpolate_patch(search, ox, oy, px - std::floor(px), py - std::floor(py), tm, patch_);
    double ddx = 0.0, ddy = 0.0;
    if (!gauss_newton_step(templ_, patch_, ddx, ddy)) return;
    px += ddx;
    py += ddy;
    if (std::abs(px) > 1.0 || std::abs(py) > 1.0) return;
    if (std::abs(ddx) < 1e-3 && std::abs(ddy) < 1e-3) break;
  }
  dx = px;
  dy = py;
}

int Localiser::match_level(int n, double s_f, double radius_m) const {
  const double post = map_->level(0).res_m;
  // The finest level whose template (the frame on map pixels) has at most
  // max_template_px pixels a side: the cost (NCC, remap, refinement) grows with its area;
  // the Gauss-Newton refinement keeps the sub-pixel fit unbiased down to about one map
  // pixel per frame pixel. Coarser while the window would be wider than max_search_px.
  int l = std::clamp(static_cast<int>(std::floor(std::log2(std::max(n * s_f / (p_.max_template_px * post), 1e-9)))) + 1,
                     0, map_->levels() - 1);
  while (l + 1 < map_->levels() && radius_m / map_->level(l).res_m > p_.max_search_px) ++l;
  return l;
}

// Template: the frame orthorectified onto the map pixels around the predicted nadir
// point (each map pixel's ground point, at the map's height there, projected through
// the pinhole at the predicted position), so relief parallax and perspective cancel; a
// prediction error d shifts the template by d (to first order in d / h), which the
// correlation measures. a = frame pixels per map pixel.
void Localiser::orthorectify(const CameraFrame& frame, const Vec2& pred, double cam_z_m, int l, double a, int tm) {
  const int n = frame.size;
  const double res = map_->level(l).res_m;
  const cv::Mat src(n, n, CV_32F, const_cast<float*>(frame.pixels.data()));
  cv::Mat blurred;
  const cv::Mat* in = &src;
  if (a > 1.2) {
    // Downsampling: low-pass to the map pixel first (the map's pixels are box means; a
    // box of a frame pixels has standard deviation a / sqrt(12)). A Gaussian stays
    // centred for any a (an even box kernel would shift the frame by half a pixel).
    cv::GaussianBlur(src, blurred, cv::Size(0, 0), a / std::sqrt(12.0), 0.0, cv::BORDER_REPLICATE);
    in = &blurred;
  }
  const double half = 0.5 * tm;
  map_x_.create(tm, tm, CV_32F);
  map_y_.create(tm, tm, CV_32F);
  const RadianceMap::HeightView hv = map_->radiance().height_view(std::min(l, map_->radiance().levels() - 1));
  const double nk = n / camera_.k();
  for (int v = 0; v < tm; ++v) {
    const double dy = (v + 0.5 - half) * res;
    float* mx = map_x_.ptr<float>(v);
    float* my = map_y_.ptr<float>(v);
    for (int u = 0; u < tm; ++u) {
      const double dx = (u + 0.5 - half) * res;
      const double depth = std::max(cam_z_m - hv.at(pred.x() + dx, pred.y() + dy), 1.0);
      mx[u] = static_cast<float>(dx / depth * nk + 0.5 * n - 0.5);
      my[u] = static_cast<float>(0.5 * n - 0.5 - dy / depth * nk);
    }
  }
  cv::remap(*in, templ_, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

Fix Localiser::peak_fix(const cv::Mat& search, double peak, int ax, int ay, int l, const Window& w, int n) {
  const MapLevel& m = map_->level(l);
  const double res = m.res_m;
  auto r = [this, ax, ay](int dx, int dy) { return static_cast<double>(result_.at<float>(ay + dy, ax + dx)); };
  const double c = r(0, 0);
  const double hxx = r(1, 0) - 2.0 * c + r(-1, 0);
  const double hyy = r(0, 1) - 2.0 * c + r(0, -1);
  const double hxy = 0.25 * (r(1, 1) - r(1, -1) - r(-1, 1) + r(-1, -1));
  Mat2 neg_h;
  neg_h << -hxx, -hxy, -hxy, -hyy;
  if (!(neg_h(0, 0) > 0.0 && neg_h(1, 1) > 0.0 && neg_h.determinant() > 0.0)) return no_fix("flat peak", l, res);
  double dx = std::clamp(0.5 * (r(-1, 0) - r(1, 0)) / hxx, -0.5, 0.5);
  double dy = std::clamp(0.5 * (r(0, -1) - r(0, 1)) / hyy, -0.5, 0.5);
  refine(search, ax, ay, dx, dy);

  Fix f;
  f.valid = true;
  f.peak = peak;
  f.level = l;
  f.map_res_m = res;
  f.xy_m = Vec2(m.x0_m + (w.q0 + ax + dx + w.half) * res, m.y0_m + (w.p0 + ay + dy + w.half) * res);
  // Independent pixels: the frame's, or the template's when it is the coarser.
  const double n_ind = std::min(static_cast<double>(w.tm) * w.tm, static_cast<double>(n) * n);
  const double scale2 = p_.fix_sigma_scale * p_.fix_sigma_scale;
  const Mat2 cov_px = scale2 * std::max(1.0 - peak, 1e-6) / n_ind * neg_h.inverse() +
                      Mat2::Identity() * p_.fix_sigma_floor_px * p_.fix_sigma_floor_px;
  f.cov_m2 = cov_px * res * res;
  return f;
}

Fix Localiser::locate(const CameraFrame& frame, const Vec2& pred, const Mat2& pred_cov, double cam_z_m) {
  const int n = frame.size;
  if (n < 4 || static_cast<int>(frame.pixels.size()) != n * n) return no_fix("no frame", -1, 0.0);
  // Ground size of a frame pixel over the mean ground of the footprint.
  const double h0 = cam_z_m - map_->ground_z_m(pred.x(), pred.y());
  const double height_m = cam_z_m - map_->ground_z_m(pred.x(), pred.y(), footprint_level(*map_, camera_, h0));
  if (!(height_m > 1.0)) return no_fix("below the ground", -1, 0.0);
  const double s_f = camera_.k() * height_m / n;
  const double ca = pred_cov(0, 0), cd = pred_cov(1, 1), cb = 0.5 * (pred_cov(0, 1) + pred_cov(1, 0));
  const double sigma_pred =
      std::sqrt(std::max(0.0, 0.5 * (ca + cd) + std::hypot(0.5 * (ca - cd), cb)));  // largest axis
  const double radius_m = p_.search_sigmas * sigma_pred;
  const int l = match_level(n, s_f, radius_m);
  const MapLevel& m = map_->level(l);
  const double res = m.res_m;
  const double a = res / s_f;
  const int tm = std::max(4, static_cast<int>(std::floor(n / a + 1e-9)));  // inside the frame
  orthorectify(frame, pred, cam_z_m, l, a, tm);
  cv::Scalar t_mean, t_std;
  cv::meanStdDev(templ_, t_mean, t_std);
  if (t_std[0] < p_.min_contrast) return no_fix("texture-less frame", l, res);

  // Search window: the template centre sits at x = x0 + (q0 + du + tm / 2) res for a
  // placement du; the predicted centre is at du = w.
  const double half = 0.5 * tm;
  const int w = std::max(2, static_cast<int>(std::ceil(radius_m / res)) + 1);
  const int q0 = static_cast<int>(std::lround((pred.x() - m.x0_m) / res - half)) - w;
  const int p0 = static_cast<int>(std::lround((pred.y() - m.y0_m) / res - half)) - w;
  const int side = tm + 2 * w;
  if (q0 < 0 || p0 < 0 || q0 + side > m.image.cols || p0 + side > m.image.rows)
    return no_fix("window off the map", l, res);
  cv::Mat search = m.image(cv::Rect(q0, p0, side, side));
  if (1.0 / a > 1.5) {
    // The template carries the frame's pixel blur (box of 1 / a map pixels, then bilinear
    // interpolation); give the map the same (about its standard deviation), centred.
    cv::GaussianBlur(search, search_blur_, cv::Size(0, 0), 0.3 / a, 0.0, cv::BORDER_REPLICATE);
    search = search_blur_;
  }
  cv::Scalar s_mean, s_std;
  cv::meanStdDev(search, s_mean, s_std);
  if (s_std[0] < p_.min_contrast) return no_fix("texture-less map", l, res);

  cv::matchTemplate(search, templ_, result_, cv::TM_CCOEFF_NORMED);
  double peak = 0.0;
  cv::Point at;
  cv::minMaxLoc(result_, nullptr, &peak, nullptr, &at);
  if (!(peak >= p_.min_peak)) return no_fix("weak peak", l, res);
  if (at.x < 1 || at.y < 1 || at.x > result_.cols - 2 || at.y > result_.rows - 2)
    return no_fix("peak on the window edge", l, res);
  return peak_fix(search, peak, at.x, at.y, l, Window{q0, p0, half, tm}, n);
}

}  // namespace pinpoint::nav

// Map-relative localisation of one camera frame (the TRN measurement): the frame is
// warped to the pixel scale of a reference-map level (its ground pixel is k h / N at
// height h above the mean ground of the footprint; the level nearest that scale) and
// orthorectified with the map's heights at the predicted position, correlated by normalised
// cross-correlation (cv::matchTemplate, TM_CCOEFF_NORMED) over a window of the map
// around the predicted position, and the peak is refined to sub-pixel by a parabola
// through its neighbours on each axis. The fix is the horizontal camera position.
//
// Covariance from the peak: for a template of n independent pixels matched under white
// mismatch, the Cramer-Rao bound of the shift is sigma_n^2 (sum grad I grad I^T)^-1; with
// NCC, 1 - rho ~ sigma_n^2 / sigma_I^2 and the correlation's Hessian -H ~ sum grad I
// grad I^T / (n sigma_I^2), so Sigma = (1 - rho) / n (-H)^-1 [map pixel^2], times
// fix_sigma_scale^2 (the mismatch is not white), plus a floor. No fix (and a covariance
// of kNoFixVariance) when the map window or the frame has no texture, the peak is weak,
// on the window's edge, or not a maximum (the Hessian not negative definite): a
// texture-less frame gives a large covariance, never a confident wrong position.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <Eigen/LU>
#include <opencv2/core.hpp>

#include "nav/reference_map.hpp"
#include "sim/camera/pinhole.hpp"
#include "sim/config.hpp"
#include "sim/observation.hpp"

namespace pinpoint::nav {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

constexpr double kNoFixVariance = 1e12;  // m^2: "no information"

struct Fix {
  bool valid = false;
  Vec2 xy_m = Vec2::Zero();
  Mat2 cov_m2 = Mat2::Identity() * kNoFixVariance;
  double peak = 0.0;        // NCC at the integer peak
  int level = -1;           // map level matched
  double map_res_m = 0.0;   // its pixel size
  const char* reason = "";  // why there is no fix
};

class Localiser {
 public:
  // The localiser's parameters are the configuration's [nav] table (one definition, its
  // defaults in sim/config.hpp); the filter's fields there are not read.
  Localiser(std::shared_ptr<const ReferenceMap> map, const PinholeCamera& camera, const NavParams& params);
  // predicted_xy / predicted_cov: the filter's horizontal estimate; cam_z_m: its camera
  // height (target frame z), which with the map's heights sets the frame's ground scale.
  Fix locate(const CameraFrame& frame, const Vec2& predicted_xy_m, const Mat2& predicted_cov_m2, double cam_z_m);
  const ReferenceMap& map() const { return *map_; }

 private:
  // The steps of locate(): the map level for the frame's pixel scale and the search
  // radius; the frame orthorectified onto that level's pixels around the prediction (into
  // templ_); the fix from the correlation peak at `at` (sub-pixel fit, covariance).
  int match_level(int n, double s_f, double radius_m) const;
  void orthorectify(const CameraFrame& frame, const Vec2& pred, double cam_z_m, int l, double a, int tm);
  struct Window {
    int q0, p0;   // the search window's corner, map pixels
    double half;  // half the template side, map pixels
    int tm;       // template side
  };
  Fix peak_fix(const cv::Mat& search, double peak, int ax, int ay, int l, const Window& w, int n);
  void refine(const cv::Mat& search, int ix, int iy, double& dx, double& dy);
  std::shared_ptr<const ReferenceMap> map_;
  PinholeCamera camera_;
  NavParams p_;
  cv::Mat templ_, result_, map_x_, map_y_, search_blur_;  // reused: no allocation per frame once grown
  std::vector<double> patch_;                             // refine(): the interpolated map around the placement
};

// Height-pyramid level whose cells are about a quarter of the camera footprint at height
// h: its height is the mean ground the footprint's scale refers to.
int footprint_level(const ReferenceMap& map, const PinholeCamera& cam, double height_m);

}  // namespace pinpoint::nav

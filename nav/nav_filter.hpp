// The navigation filter: a linear Kalman filter on x = (r, v) [target frame], propagated
// with the commanded thrust through the nominal engine (no failure known) and a mass
// model (m' = -|T| / (Isp g0) from the nominal wet mass), under nominal gravity:
//   r+ = r + v dt + a dt^2 / 2,  v+ = v + a dt,  a = T / m + g,
// with white acceleration noise (accel_sigma_mps2: the dispersions of gravity and mass
// and the engine failures it does not know about). Updated by scalar measurements of z
// (the altimeter's altitude plus the map's ground height under the estimate) and v_z,
// and by the horizontal TRN fixes, gated on their Mahalanobis distance. Joseph-form
// updates keep P symmetric positive definite.
#pragma once
#include <Eigen/Core>
#include <Eigen/LU>

#include "sim/config.hpp"
#include "sim/dynamics.hpp"
#include "sim/vec.hpp"

namespace pinpoint::nav {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct NavFilterParams {
  double accel_sigma_mps2 = 0.3;
  double gate_chi2 = 13.8;
  Vec3 gravity_mps2{0.0, 0.0, -1.62};
  EngineLimits engine;  // nominal: no failure (from() sets it from the vehicle; sim types keep no defaults)
  double isp_s = 225.0, g0_mps2 = 9.80665, dry_mass_kg = 1000.0;
  static NavFilterParams from(const Config& c);
};

class NavFilter {
 public:
  explicit NavFilter(const NavFilterParams& p) : p_(p) {}
  void reset(const Vec6& x, const Mat6& P, double m_kg);
  // Holds `thrust_cmd_n` over dt_s.
  void propagate(const Vec3& thrust_cmd_n, double dt_s);
  // Scalar measurement z = h^T x + noise of variance var; false when gated out
  // (gate <= 0: never).
  bool update_scalar(const Vec6& h, double z, double var, double gate_chi2 = 0.0);
  // Horizontal position fix (r_x, r_y) with covariance R; gated with gate_chi2.
  bool update_position_xy(const Eigen::Vector2d& xy_m, const Eigen::Matrix2d& R);

  Vec3 r_m() const { return x_.head<3>(); }
  Vec3 v_mps() const { return x_.tail<3>(); }
  const Vec6& x() const { return x_; }
  const Mat6& P() const { return P_; }
  double m_kg() const { return m_kg_; }
  const NavFilterParams& params() const { return p_; }

 private:
  NavFilterParams p_;
  Vec6 x_ = Vec6::Zero();
  Mat6 P_ = Mat6::Identity();
  double m_kg_ = 0.0;
};

// Process noise of white acceleration of spectral density q = sigma^2 over dt.
Mat6 white_accel_q(double sigma_mps2, double dt_s);

}  // namespace pinpoint::nav

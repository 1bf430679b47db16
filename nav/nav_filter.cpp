#include "nav/nav_filter.hpp"

#include <algorithm>

namespace pinpoint::nav {

NavFilterParams NavFilterParams::from(const Config& c) {
  NavFilterParams p;
  p.accel_sigma_mps2 = c.nav.accel_sigma_mps2;
  p.gate_chi2 = c.nav.gate_chi2;
  p.gravity_mps2 = Vec3(0.0, 0.0, -c.world.gravity_mps2);
  p.engine.tmax_n = c.vehicle.tmax_n;
  p.engine.tmin_n = c.vehicle.tmin_n;
  p.isp_s = c.vehicle.isp_s;
  p.g0_mps2 = c.vehicle.g0_mps2;
  p.dry_mass_kg = c.vehicle.dry_mass_kg;
  return p;
}

Mat6 white_accel_q(double sigma, double dt) {
  const double q = sigma * sigma;
  Mat6 Q = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    Q(i, i) = q * dt * dt * dt / 3.0;
    Q(i, i + 3) = Q(i + 3, i) = q * dt * dt / 2.0;
    Q(i + 3, i + 3) = q * dt;
  }
  return Q;
}

void NavFilter::reset(const Vec6& x, const Mat6& P, double m_kg) {
  x_ = x;
  P_ = P;
  m_kg_ = m_kg;
}

void NavFilter::propagate(const Vec3& thrust_cmd_n, double dt) {
  if (!(dt > 0.0)) return;
  const Vec3 t = saturate_thrust(thrust_cmd_n, p_.engine, nullptr);
  const double m1 = std::max(p_.dry_mass_kg, m_kg_ - t.norm() * dt / (p_.isp_s * p_.g0_mps2));
  const Vec3 a = t / (0.5 * (m_kg_ + m1)) + p_.gravity_mps2;  // mean mass over the step
  m_kg_ = m1;
  x_.head<3>() += x_.tail<3>() * dt + 0.5 * a * dt * dt;
  x_.tail<3>() += a * dt;
  // P = F P F^T + Q with F = [I dt I; 0 I], written out on the 3 x 3 blocks.
  const Eigen::Matrix3d prr = P_.topLeftCorner<3, 3>(), prv = P_.topRightCorner<3, 3>(),
                        pvv = P_.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d nrv = prv + dt * pvv;
  P_.topLeftCorner<3, 3>() = prr + dt * (prv + prv.transpose()) + dt * dt * pvv;
  P_.topRightCorner<3, 3>() = nrv;
  P_.bottomLeftCorner<3, 3>() = nrv.transpose();
  P_ += white_accel_q(p_.accel_sigma_mps2, dt);
}

bool NavFilter::update_scalar(const Vec6& h, double z, double var, double gate) {
  const Vec6 ph = P_ * h;
  const double s = h.dot(ph) + var;
  const double innov = z - h.dot(x_);
  if (gate > 0.0 && innov * innov / s > gate) return false;
  const Vec6 k = ph / s;
  x_ += k * innov;
  const Mat6 ikh = Mat6::Identity() - k * h.transpose();
  P_ = ikh * P_ * ikh.transpose() + var * k * k.transpose();
  return true;
}

bool NavFilter::update_position_xy(const Eigen::Vector2d& xy, const Eigen::Matrix2d& R) {
  using Mat26 = Eigen::Matrix<double, 2, 6>;
  Mat26 H = Mat26::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  const Eigen::Vector2d innov = xy - x_.head<2>();
  const Eigen::Matrix2d s_inv = S.inverse();
  if (p_.gate_chi2 > 0.0 && innov.dot(s_inv * innov) > p_.gate_chi2) return false;
  const Eigen::Matrix<double, 6, 2> K = P_.leftCols<2>() * s_inv;
  x_ += K * innov;
  const Mat6 ikh = Mat6::Identity() - K * H;
  P_ = ikh * P_ * ikh.transpose() + K * R * K.transpose();
  return true;
}

}  // namespace pinpoint::nav

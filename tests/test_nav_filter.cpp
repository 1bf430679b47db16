#include "nav/nav_filter.hpp"

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include "common/rng.hpp"

using namespace pinpoint;
using nav::Mat6;
using nav::Vec6;

namespace {
Vec6 gaussian(Rng& rng, const Mat6& cov) {
  Vec6 n;
  for (int i = 0; i < 6; ++i) n(i) = rng.normal();
  return Mat6(cov.llt().matrixL()) * n;
}
// Quantile of chi^2 with nu dof (Wilson-Hilferty; ample for nu >= 100).
double chi2_quantile(double nu, double z) {
  const double a = 2.0 / (9.0 * nu);
  return nu * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
}  // namespace

// Without noise and measurements the filter flies the ballistic arc and the rocket
// equation exactly.
TEST(NavFilter, PropagationIsTheNominalModel) {
  nav::NavFilterParams p = nav::NavFilterParams::from(Config{});
  nav::NavFilter f(p);
  Vec6 x;
  x << 100.0, -20.0, 2000.0, -50.0, 3.0, -10.0;
  f.reset(x, Mat6::Identity(), 1500.0);
  const Vec3 t(1000.0, 0.0, 2000.0);
  for (int k = 0; k < 10; ++k) f.propagate(t, 0.2);
  const double mdot = t.norm() / (p.isp_s * p.g0_mps2);
  EXPECT_NEAR(f.m_kg(), 1500.0 - 2.0 * mdot, 1e-9);
  // Constant thrust over a linearly falling mass: the midpoint-mass step is exact to O(dt^2 mdot^2/m^2).
  const double m_mean = 1500.0 - mdot;
  const Vec3 a = t / m_mean + p.gravity_mps2;
  EXPECT_NEAR((f.v_mps() - (x.tail<3>() + 2.0 * a)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((f.r_m() - (x.head<3>() + 2.0 * x.tail<3>() + 2.0 * a)).norm(), 0.0, 2e-3);
  EXPECT_GT(f.P()(0, 0), 1.0 + 4.0 - 1e-9);  // position variance grew by the velocity's
}

// Consistency: truth drawn from the filter's own model (prior, white acceleration,
// measurement noise), 200 Monte Carlo runs of 150 steps with altimeter and TRN fixes of
// varying quality. The average NEES of each step lies within its two-sided 95 % bounds
// (chi^2 with 6 x 200 dof, divided by 200) at >= 90 % of the steps (95 % expected), and
// their mean over the steps within the same bounds.
TEST(NavFilter, NeesWithinItsNinetyFivePercentBounds) {
  nav::NavFilterParams p = nav::NavFilterParams::from(Config{});
  p.accel_sigma_mps2 = 0.3;
  p.gate_chi2 = 0.0;  // no gating: the consistency of the linear filter itself
  const int runs = 200, steps = 150;
  const double dt = 0.2;
  Mat6 P0 = Mat6::Zero();
  P0.diagonal() << 144.0 * 144.0, 144.0 * 144.0, 87.0 * 87.0, 5.8 * 5.8, 17.0 * 17.0, 2.9 * 2.9;
  Vec6 x0;
  x0 << 1750.0, 0.0, 2350.0, -90.0, 0.0, -25.0;
  std::vector<double> nees(steps, 0.0);
  Rng rng(derive_seed(42, 7));
  for (int m = 0; m < runs; ++m) {
    nav::NavFilter f(p), truth(p);
    Vec6 xt = x0 + gaussian(rng, P0);
    f.reset(x0, P0, 1500.0);
    truth.reset(xt, Mat6::Zero(), 1500.0);
    const Mat6 Q = nav::white_accel_q(p.accel_sigma_mps2, dt);
    for (int k = 0; k < steps; ++k) {
      const Vec3 thrust(-2000.0 + 10.0 * k, 300.0, 2400.0);
      f.propagate(thrust, dt);
      truth.propagate(thrust, dt);
      xt = truth.x() + gaussian(rng, Q);
      truth.reset(xt, Mat6::Zero(), truth.m_kg());
      Vec6 hz = Vec6::Zero(), hv = Vec6::Zero();
      hz(2) = 1.0;
      hv(5) = 1.0;
      f.update_scalar(hz, xt(2) + 2.0 * rng.normal(), 4.0);
      f.update_scalar(hv, xt(5) + 0.1 * rng.normal(), 0.01);
      if (k % 3 != 2) {  // a fix on two steps of three, sigma 3-30 m, correlated axes
        const double s = 3.0 + 27.0 * rng.uniform();
        Eigen::Matrix2d R;
        R << s * s, 0.3 * s * s, 0.3 * s * s, 0.6 * s * s;
        const Eigen::Matrix2d L = R.llt().matrixL();
        const Eigen::Vector2d n(rng.normal(), rng.normal());
        EXPECT_TRUE(f.update_position_xy(xt.head<2>() + L * n, R));
      }
      const Vec6 e = f.x() - xt;
      nees[static_cast<size_t>(k)] += e.dot(f.P().ldlt().solve(e)) / runs;
    }
  }
  const double lo = chi2_quantile(6.0 * runs, -1.96) / runs, hi = chi2_quantile(6.0 * runs, 1.96) / runs;
  int inside = 0;
  double total = 0.0;
  for (const double e : nees) {
    inside += (e >= lo && e <= hi) ? 1 : 0;
    total += e;
  }
  std::printf("average NEES per step: %d of %d steps inside [%.3f, %.3f], mean over the steps %.3f\n", inside, steps,
              lo, hi, total / steps);
  EXPECT_GE(inside, static_cast<int>(0.9 * steps)) << "bounds [" << lo << ", " << hi << "]";
  // The steps' averages are correlated in time, so their mean is held to one step's bounds.
  EXPECT_GE(total / steps, lo);
  EXPECT_LE(total / steps, hi);
}

// A fix far outside the predicted covariance is gated out and leaves the estimate alone.
TEST(NavFilter, GatesOutliers) {
  nav::NavFilterParams p = nav::NavFilterParams::from(Config{});
  nav::NavFilter f(p);
  Vec6 x = Vec6::Zero();
  f.reset(x, Mat6::Identity() * 25.0, 1500.0);
  EXPECT_FALSE(f.update_position_xy(Eigen::Vector2d(500.0, 0.0), Eigen::Matrix2d::Identity() * 4.0));
  EXPECT_EQ(f.x(), x);
  EXPECT_TRUE(f.update_position_xy(Eigen::Vector2d(5.0, 0.0), Eigen::Matrix2d::Identity() * 4.0));
  EXPECT_NEAR(f.x()(0), 5.0 * 25.0 / 29.0, 1e-12);
}

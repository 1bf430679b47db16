#include "sim/zemzev.hpp"

#include <algorithm>
#include <cmath>

namespace pinpoint {

namespace {
double quartic(double t, double c4, double c2, double c1, double c0) {
  const double t2 = t * t;
  return c4 * t2 * t2 + c2 * t2 + c1 * t + c0;
}
}  // namespace

double zemzev_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, const ZemZevParams& p) {
  const Vec3 dr = p.r_f_m - r_m;
  const Vec3& vf = p.v_f_mps;
  const double c4 = g_mps2.squaredNorm();
  const double c2 = -4.0 * (v_mps.squaredNorm() + v_mps.dot(vf) + vf.squaredNorm());
  const double c1 = 24.0 * dr.dot(v_mps + vf);
  const double c0 = -36.0 * dr.squaredNorm();
  // The quartic is <= 0 at t = 0 and grows without bound (c4 > 0): scan a geometric grid
  // for the first sign change from negative to positive, then bisect.
  double lo = 0.0;
  double f_lo = c0;
  double hi = 0.0;
  bool bracketed = false;
  for (double t = 1e-3; t < 1e5; t *= 1.02) {
    const double f = quartic(t, c4, c2, c1, c0);
    if (f_lo <= 0.0 && f > 0.0) {
      hi = t;
      bracketed = true;
      break;
    }
    lo = t;
    f_lo = f;
  }
  if (!bracketed) return p.tgo_min_s;  // zero gravity and no solution: fall back
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (quartic(mid, c4, c2, c1, c0) > 0.0) hi = mid; else lo = mid;
  }
  return 0.5 * (lo + hi);
}

Vec3 zemzev_acceleration(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo_s, const ZemZevParams& p) {
  const Vec3 zem = p.r_f_m - (r_m + v_mps * tgo_s + 0.5 * g_mps2 * tgo_s * tgo_s);
  const Vec3 zev = p.v_f_mps - (v_mps + g_mps2 * tgo_s);
  return 6.0 * zem / (tgo_s * tgo_s) - 2.0 * zev / tgo_s;
}

Vec3 ZemZevGuidance::command_n(const Observation& obs) {
  const Truth& x = obs.truth;
  const double tgo = std::max(p_.tgo_min_s, zemzev_time_to_go(x.r_m, x.v_mps, x.gravity_mps2, p_));
  last_tgo_s_ = tgo;
  return x.m_kg * zemzev_acceleration(x.r_m, x.v_mps, x.gravity_mps2, tgo, p_);
}

ZemZevParams zemzev_params(const Config& config) {
  ZemZevParams p;
  p.v_f_mps = config.target.v_mps;
  return p;
}

}  // namespace pinpoint

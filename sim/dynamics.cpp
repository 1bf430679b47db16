#include "sim/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace pinpoint {

Vec3 saturate_thrust(const Vec3& command_n, const EngineLimits& limits, bool* saturated) {
  Vec3 t = command_n;
  if (!t.allFinite()) t.setZero();  // a non-finite command cannot be flown: engine off
  if (limits.failure_axis >= 0 && limits.failure_axis < 3) {
    const double cap = limits.failure_factor * limits.tmax_n;
    t[limits.failure_axis] = std::clamp(t[limits.failure_axis], -cap, cap);
  }
  const double norm = t.norm();
  if (norm > limits.tmax_n) {
    t *= limits.tmax_n / norm;
  } else if (limits.tmin_n > 0.0 && norm < limits.tmin_n) {
    t = norm > 0.0 ? Vec3(t * (limits.tmin_n / norm)) : Vec3(0.0, 0.0, limits.tmin_n);
  }
  if (saturated) *saturated = !command_n.allFinite() || (t - command_n).norm() > 1e-9 * std::max(1.0, limits.tmax_n);
  return t;
}

StateRate state_rate(const State& s, const Vec3& thrust_n, const DynamicsParams& p) {
  return {s.v_mps, p.gravity_mps2 + thrust_n / s.m_kg, -thrust_n.norm() / p.exhaust_velocity_mps};
}

namespace {
State advance(const State& s, const StateRate& k, double h) {
  return {s.r_m + h * k.dr, s.v_mps + h * k.dv, s.m_kg + h * k.dm};
}
}  // namespace

State rk4_step(const State& s, const Vec3& thrust_n, const DynamicsParams& p, double h) {
  const StateRate k1 = state_rate(s, thrust_n, p);
  const StateRate k2 = state_rate(advance(s, k1, 0.5 * h), thrust_n, p);
  const StateRate k3 = state_rate(advance(s, k2, 0.5 * h), thrust_n, p);
  const StateRate k4 = state_rate(advance(s, k3, h), thrust_n, p);
  State out;
  out.r_m = s.r_m + (h / 6.0) * (k1.dr + 2.0 * k2.dr + 2.0 * k3.dr + k4.dr);
  out.v_mps = s.v_mps + (h / 6.0) * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  out.m_kg = s.m_kg + (h / 6.0) * (k1.dm + 2.0 * k2.dm + 2.0 * k3.dm + k4.dm);
  return out;
}

namespace {
// Cubic Hermite basis on u in [0, 1] for values (p0, p1) and slopes (m0, m1) per unit u.
double hermite(double p0, double m0, double p1, double m1, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
}
double hermite_d(double p0, double m0, double p1, double m1, double u) {
  const double u2 = u * u;
  return (6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * p1 + (3 * u2 - 2 * u) * m1;
}
}  // namespace

Crossing interpolate_crossing(const State& a, const State& b, double h) {
  // Bracketed root of the Hermite z(u): bisection keeps the bracket, Newton speeds it up.
  const double z0 = a.r_m.z(), z1 = b.r_m.z();
  const double m0 = a.v_mps.z() * h, m1 = b.v_mps.z() * h;
  double lo = 0.0, hi = 1.0;
  double u = (z0 - z1) != 0.0 ? std::clamp(z0 / (z0 - z1), 0.0, 1.0) : 0.5;
  for (int it = 0; it < 60; ++it) {
    const double f = hermite(z0, m0, z1, m1, u);
    if (std::abs(f) < 1e-12) break;
    if ((f > 0.0) == (z0 > 0.0))
      lo = u;
    else
      hi = u;
    const double df = hermite_d(z0, m0, z1, m1, u);
    double next = df != 0.0 ? u - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    u = next;
  }
  Crossing c;
  c.t_s = u * h;
  for (int i = 0; i < 3; ++i) {
    const double p0 = a.r_m[i], p1 = b.r_m[i];
    const double s0 = a.v_mps[i] * h, s1 = b.v_mps[i] * h;
    c.state.r_m[i] = hermite(p0, s0, p1, s1, u);
    c.state.v_mps[i] = hermite_d(p0, s0, p1, s1, u) / h;
  }
  c.state.r_m.z() = 0.0;  // by construction of the root
  c.state.m_kg = a.m_kg + u * (b.m_kg - a.m_kg);
  return c;
}

}  // namespace pinpoint

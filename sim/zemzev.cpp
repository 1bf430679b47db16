#include "sim/zemzev.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
    if (quartic(mid, c4, c2, c1, c0) > 0.0)
      hi = mid;
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}

Vec3 zemzev_acceleration(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo_s, const ZemZevParams& p) {
  const Vec3 zem = p.r_f_m - (r_m + v_mps * tgo_s + 0.5 * g_mps2 * tgo_s * tgo_s);
  const Vec3 zev = p.v_f_mps - (v_mps + g_mps2 * tgo_s);
  return 6.0 * zem / (tgo_s * tgo_s) - 2.0 * zev / tgo_s;
}

Vec3 zemzev_hold_acceleration(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, const ZemZevParams& p) {
  const double rate = std::max(std::abs(p.v_f_mps.z()), 0.1);
  const double tgo = std::max(p.hold_tgo_min_s, r_m.z() / rate);
  Vec3 a;
  for (int i = 0; i < 2; ++i) {
    const double zem = -(r_m[i] + v_mps[i] * tgo + 0.5 * g_mps2[i] * tgo * tgo);
    const double zev = p.v_f_mps[i] - (v_mps[i] + g_mps2[i] * tgo);
    a[i] = 6.0 * zem / (tgo * tgo) - 2.0 * zev / tgo;
  }
  a.z() = -g_mps2.z() + (p.v_f_mps.z() - v_mps.z()) / p.hold_tau_s;
  return a;
}

namespace {
// The two ends of the energy-optimal profile for time to go tgo (linear in time): u0 is
// ZEM/ZEV's command, u1 the thrust acceleration at the crossing.
struct Ends {
  Vec3 u0, u1;
};
Ends profile_ends(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo, const ZemZevParams& p) {
  const Vec3 zem = p.r_f_m - (r_m + v_mps * tgo + 0.5 * g_mps2 * tgo * tgo);
  const Vec3 zev = p.v_f_mps - (v_mps + g_mps2 * tgo);
  return {6.0 * zem / (tgo * tgo) - 2.0 * zev / tgo, -6.0 * zem / (tgo * tgo) + 4.0 * zev / tgo};
}

// The profile's excess over the cap on one axis (<= 0: within it) and its energy.
struct Profile {
  double excess, energy;
};
Profile profile(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo, int axis, double limit_mps2,
                const ZemZevParams& p) {
  const auto [u0, u1] = profile_ends(r_m, v_mps, g_mps2, tgo, p);
  const Vec3 c2 = (u1 - u0) / tgo;
  const double excess = std::max(std::abs(u0[axis]), std::abs(u1[axis])) - limit_mps2;
  return {excess, tgo * (u0.squaredNorm() + tgo * u0.dot(c2) + tgo * tgo * c2.squaredNorm() / 3.0)};
}
}  // namespace

double zemzev_capped_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double m_kg, int axis,
                                double cap_n, const ZemZevParams& p) {
  const double root = std::max(p.tgo_min_s, zemzev_time_to_go(r_m, v_mps, g_mps2, p));
  if (axis < 0 || axis > 2) return root;
  const double limit = p.cap_margin * cap_n / m_kg;
  if (profile(r_m, v_mps, g_mps2, root, axis, limit, p).excess <= 0.0) return root;
  double best = root, best_energy = std::numeric_limits<double>::infinity();
  double least = root, least_excess = std::numeric_limits<double>::infinity();
  for (double t = 0.5 * root; t <= 4.0 * root; t *= 1.02) {
    if (t < p.tgo_min_s) continue;
    const Profile q = profile(r_m, v_mps, g_mps2, t, axis, limit, p);
    if (q.excess <= 0.0 && q.energy < best_energy) best = t, best_energy = q.energy;
    if (q.excess < least_excess) least = t, least_excess = q.excess;
  }
  return std::isfinite(best_energy) ? best : least;
}

namespace {
// The linear profile's propellant measure, integral of |c1 + c2 tau| over [0, t]
// (Simpson, 16 intervals: the norm of a linear function is smooth unless it passes
// through zero, where the error is a small share of a burn that is small there), and its
// peak |u| (at an end: the norm of a linear function is convex).
struct LeanProfile {
  double fuel, peak, axis_peak;
};
LeanProfile lean_profile(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo, int axis,
                         const ZemZevParams& p) {
  const auto [u0, u1] = profile_ends(r_m, v_mps, g_mps2, tgo, p);
  constexpr int kN = 16;
  double sum = 0.0;
  for (int k = 0; k <= kN; ++k) {
    const double w = (k == 0 || k == kN) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    const double s = static_cast<double>(k) / kN;
    sum += w * ((1.0 - s) * u0 + s * u1).norm();
  }
  const double axis_peak = axis >= 0 && axis <= 2 ? std::max(std::abs(u0[axis]), std::abs(u1[axis])) : 0.0;
  return {sum * tgo / (3.0 * kN), std::max(u0.norm(), u1.norm()), axis_peak};
}
}  // namespace

double zemzev_lean_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double m_kg, int axis,
                              double cap_n, const ZemZevParams& p) {
  const double root = std::max(p.tgo_min_s, zemzev_time_to_go(r_m, v_mps, g_mps2, p));
  const double limit = p.lean_share * p.tmax_n / m_kg;
  const bool capped = axis >= 0 && axis <= 2;
  const double axis_limit = capped ? p.cap_margin * cap_n / m_kg : 0.0;
  double best = root, best_fuel = std::numeric_limits<double>::infinity();
  double least = root, least_excess = std::numeric_limits<double>::infinity();
  for (double t = 0.3 * root; t <= 1.5 * root; t *= 1.02) {
    if (t < p.tgo_min_s) continue;
    const LeanProfile q = lean_profile(r_m, v_mps, g_mps2, t, axis, p);
    const double excess = std::max(q.peak - limit, capped ? q.axis_peak - axis_limit : -1.0);
    if (excess <= 0.0 && q.fuel < best_fuel) best = t, best_fuel = q.fuel;
    if (excess < least_excess) least = t, least_excess = excess;
  }
  return std::isfinite(best_fuel) ? best : least;
}

void ZemZevGuidance::reset(const Scenario& scenario) {
  failed_axis_ = p_.informed || p_.revealed ? scenario.failure_axis : -1;
  cap_n_ = scenario.failure_factor * p_.tmax_n;
  acting_ = failed_axis_ >= 0 && !p_.revealed;
  have_prev_ = false;
  started_ = false;
}

// Whether the last guidance period's delivered thrust on the failed axis reached the cap:
// m (dv/dt - g) along it, with the mean mass of the period.
bool ZemZevGuidance::saw_cap(const Observation& obs) {
  if (failed_axis_ < 0) return false;
  const Truth& x = obs.truth;
  const bool had = have_prev_;
  const double dt = obs.t_s - prev_t_s_;
  const Truth prev = prev_;
  prev_ = x;
  prev_t_s_ = obs.t_s;
  have_prev_ = true;
  if (!had || !(dt > 0.0)) return false;
  const int i = failed_axis_;
  const double a = (x.v_mps[i] - prev.v_mps[i]) / dt - 0.5 * (x.gravity_mps2[i] + prev.gravity_mps2[i]);
  return 0.5 * (x.m_kg + prev.m_kg) * std::abs(a) >= p_.reveal_share * cap_n_;
}

Vec3 ZemZevGuidance::command_n(const Observation& obs) {
  const Truth& x = obs.truth;
  if (!started_) t0_s_ = obs.t_s, started_ = true;
  if (p_.revealed && !acting_) acting_ = saw_cap(obs);
  if (obs.t_s - t0_s_ < p_.probe_s - 1e-9) return Vec3(0.0, 0.0, p_.tmax_n);
  if (p_.hold_m > 0.0 && x.r_m.z() <= p_.hold_m) {
    last_tgo_s_ = x.r_m.z() / std::max(std::abs(p_.v_f_mps.z()), 0.1);
    return x.m_kg * zemzev_hold_acceleration(x.r_m, x.v_mps, x.gravity_mps2, p_);
  }
  const int axis = acting_ ? failed_axis_ : -1;
  double tgo = 0.0;
  if (p_.lean_share > 0.0)
    tgo = zemzev_lean_time_to_go(x.r_m, x.v_mps, x.gravity_mps2, x.m_kg, axis, cap_n_, p_);
  else if (acting_)
    tgo = zemzev_capped_time_to_go(x.r_m, x.v_mps, x.gravity_mps2, x.m_kg, axis, cap_n_, p_);
  else
    tgo = std::max(p_.tgo_min_s, zemzev_time_to_go(x.r_m, x.v_mps, x.gravity_mps2, p_));
  last_tgo_s_ = tgo;
  return x.m_kg * zemzev_acceleration(x.r_m, x.v_mps, x.gravity_mps2, tgo, p_);
}

namespace {
constexpr const char* kHoldSuffix = "-hold";
constexpr std::size_t kHoldSuffixLen = 5;
bool has_hold(const std::string& name) {
  return name.size() > kHoldSuffixLen && name.compare(name.size() - kHoldSuffixLen, kHoldSuffixLen, kHoldSuffix) == 0;
}
std::string without_hold(const std::string& name) {
  return has_hold(name) ? name.substr(0, name.size() - kHoldSuffixLen) : name;
}
bool is_base_law(const std::string& name) {
  return name == "zemzev" || name == "zemzev-informed" || name == "zemzev-revealed" || name == "zemzev-probing" ||
         name == "zemzev-lean" || name == "zemzev-probing-lean";
}
}  // namespace

bool is_zemzev_law(const std::string& name) { return is_base_law(without_hold(name)); }

ZemZevParams zemzev_law_params(const Config& config, const std::string& full_name) {
  const std::string name = without_hold(full_name);
  ZemZevParams p = zemzev_params(config, name == "zemzev-informed");
  p.revealed = name == "zemzev-revealed" || name == "zemzev-probing";
  if (name == "zemzev-probing" || name == "zemzev-probing-lean") p.probe_s = 1.0;
  if (name == "zemzev-probing-lean") p.revealed = true;
  if (name == "zemzev-lean" || name == "zemzev-probing-lean") {
    // 0.9 of Tmax: 1.13 x the optimum over the 200 test episodes with the probe, every one
    // landed (0.8: 1.17 x; 1.0: 1.11 x, but no margin left for a student's errors).
    p.lean_share = 0.9;
  }
  if (has_hold(full_name)) {
    // 5 m: where the paper's reward field switches to the target's descent rate (spec §7).
    p.hold_m = 5.0;
    p.r_f_m = Vec3(0.0, 0.0, p.hold_m);
  }
  return p;
}

ZemZevParams zemzev_params(const Config& config, bool informed) {
  ZemZevParams p;
  p.v_f_mps = config.target.v_mps;
  p.informed = informed;
  p.tmax_n = config.vehicle.tmax_n;
  return p;
}

}  // namespace pinpoint

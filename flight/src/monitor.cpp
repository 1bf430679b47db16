// Runtime assurance (monitor.hpp): the navigator, the monitor's tests and the fallback.
#include "pinpoint/flight/monitor.hpp"

#include <cstddef>
#include <cstdint>

#include "pinpoint/flight/context.hpp"
#include "pinpoint/flight/crc32.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "pinpoint/flight/thrust.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::flight {
namespace {

// An unknown axis: a variance no measurement here comes near (the first one is taken whole).
constexpr float kUnknownPosVar = 1.0e8f;
constexpr float kUnknownVelVar = 1.0e4f;
constexpr float kTgoMinS = 0.05f;  // the simulator's ZemZevParams::tgo_min_s

bool positive(float v) { return finite_f32(v) && v > 0.0f; }

// The Kalman update of one axis by a measurement of (r, v) with variances (rr, rv);
// returns the innovation's chi^2 (2 dof).
float update_axis(NavAxis& a, float zr, float zv, float rr, float rv, bool fuse) {
  const float s00 = a.p00 + rr;
  const float s01 = a.p01;
  const float s11 = a.p11 + rv;
  const float det = s00 * s11 - s01 * s01;
  const float i00 = s11 / det;
  const float i01 = -s01 / det;
  const float i11 = s00 / det;
  const float nr = zr - a.r;
  const float nv = zv - a.v;
  const float d2 = nr * (i00 * nr + i01 * nv) + nv * (i01 * nr + i11 * nv);
  if (fuse) {
    // K = P S^-1; x += K nu; P -= K P.
    const float k00 = a.p00 * i00 + a.p01 * i01;
    const float k01 = a.p00 * i01 + a.p01 * i11;
    const float k10 = a.p01 * i00 + a.p11 * i01;
    const float k11 = a.p01 * i01 + a.p11 * i11;
    a.r += k00 * nr + k01 * nv;
    a.v += k10 * nr + k11 * nv;
    const float p00 = a.p00 - (k00 * a.p00 + k01 * a.p01);
    const float p01 = a.p01 - (k00 * a.p01 + k01 * a.p11);
    const float p11 = a.p11 - (k10 * a.p01 + k11 * a.p11);
    a.p00 = p00;
    a.p01 = p01;
    a.p11 = p11;
  }
  return d2;
}

bool prior_valid(const MonitorConfig& m) {
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    ok = ok && finite_f32(m.prior_r_m[i]) && finite_f32(m.prior_v_mps[i]) &&
         positive(m.prior_r_sigma_m[i]) && positive(m.prior_v_sigma_mps[i]);
  }
  return ok;
}

// The Kalman update of one axis by a measurement of its position alone (variance rr).
void update_axis_position(NavAxis& a, float zr, float rr) {
  const float s = a.p00 + rr;
  const float k0 = a.p00 / s;
  const float k1 = a.p01 / s;
  const float nu = zr - a.r;
  a.r += k0 * nu;
  a.v += k1 * nu;
  const float p00 = a.p00 - k0 * a.p00;
  const float p01 = a.p01 - k0 * a.p01;
  const float p11 = a.p11 - k1 * a.p01;
  a.p00 = p00;
  a.p01 = p01;
  a.p11 = p11;
}

float quartic(float t, float c4, float c2, float c1, float c0) {
  const float t2 = t * t;
  return c4 * t2 * t2 + c2 * t2 + c1 * t + c0;
}

}  // namespace

bool monitor_config_valid(const MonitorConfig& m) {
  return positive(m.wet_mass_kg) && positive(m.exhaust_velocity_mps) && positive(m.gravity_mps2) &&
         finite_f32(m.target_height_m) && m.target_height_m >= 0.0f &&
         finite_f32(m.target_vz_mps) && m.target_vz_mps <= 0.0f && positive(m.accel_sigma_mps2) &&
         positive(m.alt_sigma_m) && positive(m.vz_sigma_mps) && positive(m.est_pos_sigma_m) &&
         positive(m.est_vel_sigma_mps) && finite_f32(m.est_pos_sigma_frac) &&
         m.est_pos_sigma_frac >= 0.0f && finite_f32(m.est_vel_sigma_frac) &&
         m.est_vel_sigma_frac >= 0.0f && m.settle_steps <= 100000u && m.window_steps >= 1u &&
         m.window_steps <= kMonitorMaxWindow && positive(m.chi2_limit) && positive(m.gate_chi2) &&
         m.frozen_steps >= 2u && m.frozen_steps <= 1000u && finite_f32(m.climb_vz_mps) &&
         m.climb_steps >= 1u && m.climb_steps <= 1000u && finite_f32(m.stall_vz_mps) &&
         m.stall_steps >= 1u && m.stall_steps <= 100000u && finite_f32(m.stall_min_z_m) &&
         finite_f32(m.reach_margin) && m.reach_margin >= 0.0f &&
         finite_f32(m.reach_min_speed_mps) && m.latch_steps >= 1u && m.latch_steps <= 1000u &&
         positive(m.approach_accel_mps2) && positive(m.approach_ratio) &&
         finite_f32(m.approach_max_z_m) && finite_f32(m.approach_min_speed_mps) &&
         m.approach_min_speed_mps > 0.0f && finite_f32(m.approach_min_offset_m) &&
         m.approach_min_offset_m >= 0.0f && m.fallback_probe_steps <= 50u &&
         finite_f32(m.fallback_probe_min_z_m) && positive(m.glide_tan) &&
         positive(m.glide_margin) && finite_f32(m.glide_min_z_m) && finite_f32(m.dry_mass_kg) &&
         m.dry_mass_kg >= 0.0f && m.dry_mass_kg <= m.wet_mass_kg && finite_f32(m.fuel_margin) &&
         m.fuel_margin >= 0.0f && positive(m.fallback_reveal_share) &&
         m.fallback_reveal_share <= 1.0f && positive(m.fallback_cap_margin) &&
         m.fallback_cap_margin <= 1.0f && trn_config_valid(m.trn) && prior_valid(m) &&
         positive(m.fix_gate_chi2) && positive(m.map_alt_sigma_m);
}

void monitor_reset(MonitorState& s, const MonitorConfig& m, const TrnMapBlob* map) {
  s = MonitorState{};
  s.map = map;
  for (int i = 0; i < 3; ++i) {
    NavAxis& a = s.nav.axis[i];
    if (map != nullptr) {
      a = NavAxis{m.prior_r_m[i], m.prior_v_mps[i], m.prior_r_sigma_m[i] * m.prior_r_sigma_m[i],
                  0.0f, m.prior_v_sigma_mps[i] * m.prior_v_sigma_mps[i]};
    } else {
      a = NavAxis{0.0f, 0.0f, kUnknownPosVar, 0.0f, kUnknownVelVar};
    }
  }
  s.nav.initialised = map != nullptr;
  s.nav.mass_kg = m.wet_mass_kg;
  s.last_fix.level = -1;
}

void nav_predict(Navigator& n, const float thrust_n[3], const MonitorConfig& m, float dt_s) {
  const float q = m.accel_sigma_mps2 * m.accel_sigma_mps2;
  const float dt2 = dt_s * dt_s;
  for (int i = 0; i < 3; ++i) {
    NavAxis& a = n.axis[i];
    const float acc = thrust_n[i] / n.mass_kg - (i == 2 ? m.gravity_mps2 : 0.0f);
    a.r += a.v * dt_s + 0.5f * acc * dt2;
    a.v += acc * dt_s;
    a.p00 += 2.0f * dt_s * a.p01 + dt2 * a.p11 + 0.25f * q * dt2 * dt2;
    a.p01 += dt_s * a.p11 + 0.5f * q * dt2 * dt_s;
    a.p11 += q * dt2;
  }
  n.mass_kg = burnt_mass(n.mass_kg, thrust_n, dt_s, m.exhaust_velocity_mps, m.wet_mass_kg);
}

void nav_update_altimeter(Navigator& n, float altitude_m, float vz_mps, const MonitorConfig& m,
                          const TrnMapBlob* map) {
  // The ground at nadir: the finest level under the estimate.
  const int fine = map != nullptr ? trn_fine_level(*map, n.axis[0].r, n.axis[1].r) : -1;
  if (fine < 0) {
    update_axis(n.axis[2], altitude_m - m.target_height_m, vz_mps, m.alt_sigma_m * m.alt_sigma_m,
                m.vz_sigma_mps * m.vz_sigma_mps, true);
    return;
  }
  const float ground = trn_ground_z(*map, fine, n.axis[0].r, n.axis[1].r);
  update_axis(n.axis[2], ground + altitude_m, vz_mps, m.map_alt_sigma_m * m.map_alt_sigma_m,
              m.vz_sigma_mps * m.vz_sigma_mps, true);
}

bool nav_update_trn(MonitorState& s, const MonitorConfig& m, const float* pixels) {
  if (s.map == nullptr || pixels == nullptr) {
    return false;
  }
  const std::uint32_t crc = crc32(reinterpret_cast<const std::uint8_t*>(pixels),
                                  sizeof(float) * static_cast<std::size_t>(kImagePixels));
  const bool repeat = s.has_nav_crc && crc == s.last_nav_crc;
  s.last_nav_crc = crc;
  s.has_nav_crc = true;
  if (repeat) {
    s.last_fix = TrnFix{};
    s.last_fix.reason = kTrnRepeatedFrame;
    s.last_fix.level = -1;
    return false;
  }
  Navigator& n = s.nav;
  s.last_fix = trn_locate(*s.map, m.trn, pixels, n.axis[0].r, n.axis[1].r, n.axis[0].p00,
                          n.axis[1].p00, n.axis[2].r, s.trn);
  const TrnFix& f = s.last_fix;
  if (!f.valid) {
    return false;
  }
  // Per axis (the navigator keeps no cross-covariance): the fix's variance widened by its
  // cross term, which bounds the correlated part.
  const float cxy = f.cov_xy < 0.0f ? -f.cov_xy : f.cov_xy;
  const float rx = f.cov_xx + cxy;
  const float ry = f.cov_yy + cxy;
  const float nx = f.x_m - n.axis[0].r;
  const float ny = f.y_m - n.axis[1].r;
  const float d2 = nx * nx / (n.axis[0].p00 + rx) + ny * ny / (n.axis[1].p00 + ry);
  if (!(d2 < m.fix_gate_chi2)) {
    return false;
  }
  update_axis_position(n.axis[0], f.x_m, rx);
  update_axis_position(n.axis[1], f.y_m, ry);
  ++s.fixes_fused;
  return true;
}

float nav_update_estimate(Navigator& n, const StateEstimate& e, const MonitorConfig& m, bool fuse) {
  const float z = n.axis[2].r > 0.0f ? n.axis[2].r : 0.0f;
  const float sr = m.est_pos_sigma_m + m.est_pos_sigma_frac * z;
  const float sv = m.est_vel_sigma_mps + m.est_vel_sigma_frac * z;
  const float rr = sr * sr;
  const float rv = sv * sv;
  float d2 = 0.0f;
  for (int i = 0; i < 3; ++i) {
    d2 += update_axis(n.axis[i], e.r_m[i], e.v_mps[i], rr, rv, fuse);
  }
  n.initialised = n.initialised || fuse;
  return d2;
}

float fallback_time_to_go(const Navigator& n, const MonitorConfig& m) {
  const float vf[3] = {0.0f, 0.0f, m.target_vz_mps};
  float dr_dr = 0.0f;
  float v_sum = 0.0f;
  float dr_vvf = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const float dr = -n.axis[i].r;
    const float v = n.axis[i].v;
    dr_dr += dr * dr;
    v_sum += v * v + v * vf[i] + vf[i] * vf[i];
    dr_vvf += dr * (v + vf[i]);
  }
  const float c4 = m.gravity_mps2 * m.gravity_mps2;
  const float c2 = -4.0f * v_sum;
  const float c1 = 24.0f * dr_vvf;
  const float c0 = -36.0f * dr_dr;
  // <= 0 at t = 0 and growing without bound: the first sign change of a geometric scan
  // (1 ms to 1e5 s in 2 % steps: 931 points), then bisection.
  float lo = 0.0f;
  float hi = 0.0f;
  float t = 1.0e-3f;
  for (int i = 0; i < 940 && hi == 0.0f; ++i) {
    if (quartic(t, c4, c2, c1, c0) > 0.0f) {
      hi = t;
    } else {
      lo = t;
    }
    t *= 1.02f;
  }
  if (hi == 0.0f) {
    return kTgoMinS;
  }
  for (int i = 0; i < 40; ++i) {
    const float mid = 0.5f * (lo + hi);
    (quartic(mid, c4, c2, c1, c0) > 0.0f ? hi : lo) = mid;
  }
  const float root = 0.5f * (lo + hi);
  return root > kTgoMinS ? root : kTgoMinS;
}

void fallback_thrust(const Navigator& n, const MonitorConfig& m, float tmax_n, float thrust_n[3]) {
  fallback_thrust_for(n, m, fallback_time_to_go(n, m), tmax_n, thrust_n);
}

namespace {
// Axis i of ZEM/ZEV's linear acceleration profile for time to go t, from the navigator's
// state: the acceleration now (u0) and at touchdown (u1).
struct AxisProfile {
  float u0, u1;
};
AxisProfile axis_profile(const Navigator& n, const MonitorConfig& m, int i, float t) {
  const float g = i == 2 ? -m.gravity_mps2 : 0.0f;
  const float vf = i == 2 ? m.target_vz_mps : 0.0f;
  const float r = n.axis[i].r;
  const float v = n.axis[i].v;
  const float zem = -(r + v * t + 0.5f * g * t * t);
  const float zev = vf - (v + g * t);
  return {6.0f * zem / (t * t) - 2.0f * zev / t, -6.0f * zem / (t * t) + 4.0f * zev / t};
}

// The vertical axis of the linear profile for time to go t: its excess over `limit` at
// either end (a linear profile peaks at an end) and the whole profile's energy.
struct CapProfile {
  float excess, energy;
};
CapProfile cap_profile(const Navigator& n, const MonitorConfig& m, float t, float limit) {
  float u0[3];
  float c2[3];
  float u0u0 = 0.0f;
  float u0c2 = 0.0f;
  float c2c2 = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const AxisProfile p = axis_profile(n, m, i, t);
    u0[i] = p.u0;
    c2[i] = (p.u1 - u0[i]) / t;
    u0u0 += u0[i] * u0[i];
    u0c2 += u0[i] * c2[i];
    c2c2 += c2[i] * c2[i];
  }
  const float a0 = u0[2] < 0.0f ? -u0[2] : u0[2];
  const float end = u0[2] + c2[2] * t;
  const float a1 = end < 0.0f ? -end : end;
  const float peak = a0 > a1 ? a0 : a1;
  return {peak - limit, t * (u0u0 + t * u0c2 + t * t * c2c2 / 3.0f)};
}
}  // namespace

float fallback_capped_time_to_go(const Navigator& n, const MonitorConfig& m, float cap_n) {
  const float root = fallback_time_to_go(n, m);
  const float limit = m.fallback_cap_margin * cap_n / n.mass_kg;
  if (cap_profile(n, m, root, limit).excess <= 0.0f) {
    return root;
  }
  float best = root;
  float best_energy = -1.0f;  // none yet
  float least = root;
  float least_excess = 0.0f;
  bool have_least = false;
  float t = 0.5f * root;
  for (int i = 0; i < 106; ++i) {  // 0.5 .. 4 x the root
    const float ti = t;
    t *= 1.02f;
    if (ti < kTgoMinS) {
      continue;
    }
    const CapProfile q = cap_profile(n, m, ti, limit);
    if (q.excess <= 0.0f && (best_energy < 0.0f || q.energy < best_energy)) {
      best = ti;
      best_energy = q.energy;
    }
    if (!have_least || q.excess < least_excess) {
      least = ti;
      least_excess = q.excess;
      have_least = true;
    }
  }
  return best_energy >= 0.0f ? best : least;
}

void fallback_step(MonitorState& s, const MonitorConfig& m, const MonitorInputs& in, float period_s,
                   float thrust_n[3]) {
  if (s.probe_steps == 0u && !(s.nav.axis[2].r > m.fallback_probe_min_z_m)) {
    s.probe_steps = m.fallback_probe_steps + 1u;  // no probe: blind ZEM/ZEV
  }
  if (s.probe_steps < m.fallback_probe_steps) {
    if (s.probe_steps == 0u) {
      s.probe_vz0_mps = in.vz_mps;
      s.probe_valid = in.altimeter_ok;
    }
    s.probe_valid = s.probe_valid && in.altimeter_ok;
    ++s.probe_steps;
    thrust_n[0] = 0.0f;
    thrust_n[1] = 0.0f;
    thrust_n[2] = in.tmax_n;
    return;
  }
  if (s.probe_steps == m.fallback_probe_steps && m.fallback_probe_steps > 0u) {
    // The probe's end: the vertical thrust it delivered, m (dvz/dt + g), as a share of Tmax.
    ++s.probe_steps;
    const float dt = period_s * static_cast<float>(m.fallback_probe_steps);
    const float share =
        s.nav.mass_kg * ((in.vz_mps - s.probe_vz0_mps) / dt + m.gravity_mps2) / in.tmax_n;
    if (s.probe_valid && in.altimeter_ok && finite_f32(share) && share < m.fallback_reveal_share) {
      s.fallback_cap_n = (share > 0.05f ? share : 0.05f) * in.tmax_n;
    }
  }
  const float tgo = s.fallback_cap_n > 0.0f ? fallback_capped_time_to_go(s.nav, m, s.fallback_cap_n)
                                            : fallback_time_to_go(s.nav, m);
  fallback_thrust_for(s.nav, m, tgo, in.tmax_n, thrust_n);
}

void fallback_thrust_for(const Navigator& n, const MonitorConfig& m, float tgo, float tmax_n,
                         float thrust_n[3]) {
  float action[3];
  for (int i = 0; i < 3; ++i) {
    action[i] = n.mass_kg * axis_profile(n, m, i, tgo).u0 / tmax_n;
  }
  const ThrustCommand c = action_to_thrust(action, tmax_n);
  for (int i = 0; i < 3; ++i) {
    thrust_n[i] = c.thrust_n[i];
  }
}

namespace {

std::uint32_t frame_tests(MonitorState& s, const MonitorConfig& m, const float* pixels) {
  if (pixels == nullptr) {
    return 0u;
  }
  const std::uint32_t crc = crc32(reinterpret_cast<const std::uint8_t*>(pixels),
                                  sizeof(float) * static_cast<std::size_t>(kImagePixels));
  s.frozen_run = s.has_frame_crc && crc == s.last_frame_crc ? s.frozen_run + 1u : 0u;
  s.last_frame_crc = crc;
  s.has_frame_crc = true;
  return s.frozen_run + 1u >= m.frozen_steps ? std::uint32_t{kMonFrozen} : std::uint32_t{0};
}

std::uint32_t window_test(MonitorState& s, const MonitorConfig& m, float d2);

std::uint32_t consistency_test(MonitorState& s, const MonitorConfig& m, const StateEstimate* e,
                               std::uint32_t step) {
  if (e == nullptr) {
    return 0u;
  }
  if (s.map != nullptr) {
    // The navigator has its own horizontal measurement: the read-out is only tested.
    return s.latched == 0u && step >= m.settle_steps
               ? window_test(s, m, nav_update_estimate(s.nav, *e, m, false))
               : 0u;
  }
  if (s.latched != 0u) {
    // The fallback flies: the read-out is only a measurement now, gated one step at a time.
    if (nav_update_estimate(s.nav, *e, m, false) < m.gate_chi2) {
      (void)nav_update_estimate(s.nav, *e, m, true);
    }
    return 0u;
  }
  // While the GRU settles every read-out is fused (the first one sets the horizontal
  // state); after, one the gate refuses is tested but not fused: a read-out gone wild must
  // not drag along the navigator that checks it.
  const bool settling = step < m.settle_steps;
  const float d2 = nav_update_estimate(s.nav, *e, m, false);
  if (settling || d2 < m.gate_chi2) {
    (void)nav_update_estimate(s.nav, *e, m, true);
  }
  if (settling) {
    return 0u;
  }
  return window_test(s, m, d2);
}

// The read-out's chi^2 into the window; a violation when the window's sum exceeds the limit.
std::uint32_t window_test(MonitorState& s, const MonitorConfig& m, float d2) {
  s.chi2[s.chi2_next] = d2;
  s.chi2_next = (s.chi2_next + 1u) % m.window_steps;
  s.chi2_count = s.chi2_count < m.window_steps ? s.chi2_count + 1u : m.window_steps;
  float sum = 0.0f;
  for (std::uint32_t i = 0; i < s.chi2_count; ++i) {
    sum += s.chi2[i];
  }
  return sum > m.chi2_limit ? std::uint32_t{kMonConsistency} : std::uint32_t{0};
}

std::uint32_t altimeter_tests(MonitorState& s, const MonitorConfig& m, const MonitorInputs& in) {
  if (!in.altimeter_ok) {
    return 0u;
  }
  nav_update_altimeter(s.nav, in.altitude_m, in.vz_mps, m, s.map);
  s.climb_run = in.vz_mps > m.climb_vz_mps ? s.climb_run + 1u : 0u;
  std::uint32_t v = s.climb_run >= m.climb_steps ? std::uint32_t{kMonClimb} : std::uint32_t{0};
  // Only with the map: without it the navigator's z carries the relief under the lander
  // (tens of metres), so "above the target" is not known well enough.
  const bool above = s.map != nullptr && s.nav.axis[2].r > m.stall_min_z_m;
  s.stall_run = in.vz_mps > m.stall_vz_mps && above ? s.stall_run + 1u : 0u;
  v |= s.stall_run >= m.stall_steps ? std::uint32_t{kMonStall} : std::uint32_t{0};
  v |= s.map != nullptr && approach_violated(s.nav, m) ? std::uint32_t{kMonApproach}
                                                       : std::uint32_t{0};
  v |= s.map != nullptr && glide_violated(s.nav, m) ? std::uint32_t{kMonGlide} : std::uint32_t{0};
  v |= fuel_violated(s.nav, m, in.tmax_n) ? std::uint32_t{kMonFuel} : std::uint32_t{0};
  const float speed = -in.vz_mps;
  if (speed > m.reach_min_speed_mps) {
    const float brake = in.tmax_n / s.nav.mass_kg - m.gravity_mps2;
    const float z = in.altitude_m - m.target_height_m;
    if (!(brake > 0.0f) || z < m.reach_margin * speed * speed / (2.0f * brake)) {
      v |= kMonReach;
    }
  }
  return v;
}

}  // namespace

float approach_axis_time(float r, float v, float a) {
  const float d = r < 0.0f ? -r : r;
  const float u = r > 0.0f ? -v : v;  // speed towards the target
  const float half = 0.5f * u * u;
  if (u > 0.0f && half > a * d) {  // cannot stop short: brake through, come back
    return (u + 2.0f * static_cast<float>(sqrt_newton(static_cast<double>(half - a * d)))) / a;
  }
  return (2.0f * static_cast<float>(sqrt_newton(static_cast<double>(a * d + half))) - u) / a;
}

bool approach_violated(const Navigator& n, const MonitorConfig& m) {
  const NavAxis& x = n.axis[0];
  const NavAxis& y = n.axis[1];
  const float z = n.axis[2].r;
  const float speed = -n.axis[2].v;
  const float offset2 = x.r * x.r + y.r * y.r;
  if (!(z > 0.0f) || !(z < m.approach_max_z_m) || !(speed > m.approach_min_speed_mps) ||
      !(offset2 > m.approach_min_offset_m * m.approach_min_offset_m)) {
    return false;
  }
  const float tx = approach_axis_time(x.r, x.v, m.approach_accel_mps2);
  const float ty = approach_axis_time(y.r, y.v, m.approach_accel_mps2);
  return (tx > ty ? tx : ty) > m.approach_ratio * (z / speed);
}

bool glide_violated(const Navigator& n, const MonitorConfig& m) {
  const float z = n.axis[2].r;
  if (!(z > m.glide_min_z_m)) {
    return false;
  }
  const float x = n.axis[0].r;
  const float y = n.axis[1].r;
  const float cone = m.glide_margin * m.glide_tan;
  return z * z < cone * cone * (x * x + y * y);
}

bool fuel_violated(const Navigator& n, const MonitorConfig& m, float tmax_n) {
  float v2 = 0.0f;
  for (const NavAxis& a : n.axis) {
    v2 += a.v * a.v;
  }
  const auto speed = static_cast<float>(sqrt_newton(static_cast<double>(v2)));
  const float brake = tmax_n / n.mass_kg - m.gravity_mps2;
  if (!(brake > 0.0f)) {
    return false;  // the reach test's case
  }
  const float dv = speed + m.gravity_mps2 * (speed / brake);
  const float need = n.mass_kg * dv / m.exhaust_velocity_mps;
  return n.mass_kg - m.dry_mass_kg < m.fuel_margin * need;
}

bool monitor_step(MonitorState& s, const MonitorConfig& m, const MonitorInputs& in) {
  std::uint32_t hard = 0u;
  hard |= in.weights_fault ? std::uint32_t{kMonWeights} : std::uint32_t{0};
  hard |= in.numeric_fault ? std::uint32_t{kMonNumeric} : std::uint32_t{0};
  const std::uint32_t alt = altimeter_tests(s, m, in);
  (void)nav_update_trn(s, m, in.nav_pixels);
  const std::uint32_t soft =
      alt | frame_tests(s, m, in.frame_pixels) | consistency_test(s, m, in.estimate, in.step);
  s.violation_run = soft != 0u ? s.violation_run + 1u : 0u;
  if (s.latched == 0u && (hard != 0u || s.violation_run >= m.latch_steps)) {
    s.latched = hard | soft;
    s.switch_step = in.step;
  }
  return s.latched != 0u;
}

}  // namespace pinpoint::flight

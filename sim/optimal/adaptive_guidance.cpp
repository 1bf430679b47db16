#include "sim/optimal/adaptive_guidance.hpp"

#include <algorithm>
#include <cmath>

namespace pinpoint {

AdaptiveParams adaptive_params(const Config& config, bool informed) {
  AdaptiveParams p;
  p.informed = informed;
  Scenario nominal;
  p.vehicle = descent_problem(config, nominal);
  p.failure_factor_min = config.dispersion.failure_factor_min;
  p.failure_factor_max = config.dispersion.failure_factor_max;
  p.probe_factor = std::min(1.0, 0.5 * (1.0 + config.dispersion.failure_factor_max));
  p.fallback = zemzev_params(config);
  p.landing_pos_m = config.episode.r_lim_m;
  p.landing_vel_mps = config.episode.v_lim_mps;
  if (informed) {
    // A labeller runs on every training step, mostly off its own plan (the student flies):
    // a coarser plan (6 s intervals, a 60 s scan of the final time on 6 intervals, one
    // linearisation) re-planned from the current state every 3 s, so that a label is the
    // optimum from where the student is, not a pull back to a stale plan (re-planned every
    // 30 s, the labels saturated and the student did not learn). About 170 ms of CPU per
    // episode instead of 600 ms; 40 episodes: 124.6 kg against 122.9 kg, all within 0.1 m.
    p.plan_dt_s = 6.0;
    p.optimal.search_nodes = 6;
    p.optimal.scan_step_s = 60.0;
    p.replan_period_s = 3.0;
    p.optimal.passes = 1;
  }
  return p;
}

void AdaptiveGuidance::reset(const Scenario& scenario) {
  axis_.fill(p_.informed ? Axis::kHealthy : Axis::kUnknown);
  cap_n_.fill(p_.vehicle.tmax_n);
  if (p_.informed && scenario.failure_axis >= 0 && scenario.failure_axis < 3) {
    const auto a = static_cast<size_t>(scenario.failure_axis);
    axis_[a] = Axis::kFailed;
    cap_n_[a] = scenario.failure_factor * p_.vehicle.tmax_n;
  }
  step_ = p_.informed ? 2 : 0;  // informed: nothing to probe
  last_cmd_n_ = Vec3::Zero();
  replan_now_ = true;
  plan_ = OptimalTrajectory{};
  last_plan_try_s_ = -1e30;
  plans_ = 0;
  fallbacks_ = 0;
}

void AdaptiveGuidance::identify(const Observation& obs) {
  const double dt = obs.t_s - last_t_;
  if (p_.informed || step_ == 0 || !(dt > 0.0)) return;
  // Constant thrust over the step: dv = g dt + T int dt / m, and int dt / m = dt / m_mid
  // to a relative 1e-8 for the mass change of one step.
  const double m_mid = 0.5 * (last_m_ + obs.truth.m_kg);
  const Vec3 delivered = m_mid * ((obs.truth.v_mps - last_v_) / dt - obs.truth.gravity_mps2);
  const double tmax = p_.vehicle.tmax_n;
  const double tol =
      p_.identify_tol_frac * tmax;  // true state: far above the estimate's error, far below a failure's effect
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<size_t>(i);
    const double c = std::abs(last_cmd_n_[i]), d = std::abs(delivered[i]);
    if (c - d > tol && axis_[a] != Axis::kFailed) {
      axis_[a] = Axis::kFailed;
      cap_n_[a] = d;
      replan_now_ = true;
    } else if (axis_[a] == Axis::kUnknown && c > p_.failure_factor_max * tmax + tol && c - d <= tol) {
      axis_[a] = Axis::kHealthy;
    }
  }
}

Vec3 AdaptiveGuidance::limit(const Vec3& t) const {
  Vec3 out = t;
  for (int i = 0; i < 3; ++i) {
    if (axis_[static_cast<size_t>(i)] == Axis::kFailed)
      out[i] = std::clamp(out[i], -cap_n_[static_cast<size_t>(i)], cap_n_[static_cast<size_t>(i)]);
  }
  const double n = out.norm();
  if (n > p_.vehicle.tmax_n) out *= p_.vehicle.tmax_n / n;
  return out;
}

// A plan is usable when it exists and reaches the target to within the landing box's
// hundredth (the terminal state is elastic: an unreachable target still gives the
// closest descent, which is flown when nothing better exists).
bool AdaptiveGuidance::close(const OptimalTrajectory& t) const {
  return !t.r_m.empty() && t.miss_pos_m < 0.01 * p_.landing_pos_m && t.miss_vel_mps < 0.01 * p_.landing_vel_mps;
}

OptimalTrajectory AdaptiveGuidance::solve(const Observation& obs, bool free_time, double margin) const {
  DescentProblem q = p_.vehicle;
  q.r0_m = obs.truth.r_m;
  q.v0_mps = obs.truth.v_mps;
  q.m0_kg = obs.truth.m_kg;
  q.gravity_mps2 = obs.truth.gravity_mps2;
  q.max_time_s = p_.vehicle.max_time_s - obs.t_s;
  q.tmax_n = margin * p_.vehicle.tmax_n;
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<size_t>(i);
    q.axis_cap_n[i] = axis_[a] == Axis::kFailed    ? margin * cap_n_[a]
                      : axis_[a] == Axis::kUnknown ? margin * p_.failure_factor_min * p_.vehicle.tmax_n
                                                   : 1e30;
  }
  auto intervals = [this](double tgo) { return std::max(4, static_cast<int>(std::ceil(tgo / p_.plan_dt_s - 1e-9))); };
  OptimalTrajectory t;
  if (!free_time && !plan_.r_m.empty()) {
    const double tgo = plan_tf_s_ - obs.t_s;
    t = solve_fixed_time(q, tgo, intervals(tgo), p_.optimal);
  }
  if (!close(t)) {
    OptimalOptions o = p_.optimal;
    o.nodes = o.search_nodes;
    const OptimalTrajectory coarse = solve_fuel_optimal(q, o);
    if (!coarse.r_m.empty()) {
      OptimalTrajectory fine = solve_fixed_time(q, coarse.tf_s, intervals(coarse.tf_s), p_.optimal);
      if (!fine.r_m.empty() && (t.r_m.empty() || fine.objective < t.objective)) t = std::move(fine);
    }
  }
  return t;
}

bool AdaptiveGuidance::plan(const Observation& obs, bool free_time) {
  // The plan keeps a thrust margin for the tracking correction: a fuel-optimal descent
  // ends at full thrust, where any correction would be clipped. When no descent within the
  // margin reaches the target, one with the whole identified thrust may: it is flown
  // rather than the closest descent within the margin, which crosses fast (of the 200
  // test episodes, episode 185, z factor 0.78, crossed at 4.1 m/s on the margin's plan).
  OptimalTrajectory t = solve(obs, free_time, p_.plan_thrust_margin);
  if (!close(t) && p_.plan_thrust_margin < 1.0) {
    OptimalTrajectory full = solve(obs, true, 1.0);
    if (close(full) || (!full.r_m.empty() && (t.r_m.empty() || full.objective < t.objective))) t = std::move(full);
  }
  ++plans_;
  if (t.r_m.empty()) return false;
  plan_ = std::move(t);
  plan_t0_s_ = obs.t_s;
  plan_tf_s_ = obs.t_s + plan_.tf_s;
  return true;
}

Vec3 AdaptiveGuidance::track(const Observation& obs) const {
  const double tau = obs.t_s - plan_t0_s_;
  const int k = std::clamp(static_cast<int>(std::floor(tau / plan_.h_s + 1e-9)), 0, plan_.nodes - 1);
  const auto i = static_cast<size_t>(k);
  const double s = tau - k * plan_.h_s;
  const Vec3 a = plan_.accel_mps2[i] + obs.truth.gravity_mps2;
  const Vec3 r_ref = plan_.r_m[i] + plan_.v_mps[i] * s + 0.5 * a * s * s;
  const Vec3 v_ref = plan_.v_mps[i] + a * s;
  const double w = p_.track_omega_rps;
  return plan_.accel_mps2[i] + w * w * (r_ref - obs.truth.r_m) + 2.0 * w * (v_ref - obs.truth.v_mps);
}

Vec3 AdaptiveGuidance::command_n(const Observation& obs) {
  identify(obs);
  const double tmax = p_.vehicle.tmax_n;
  const double t = obs.t_s;
  Vec3 cmd = Vec3::Zero();
  if (step_ < 2) {
    // Probes: vertical first, then downrange, each at probe_factor x Tmax in its braking
    // direction, the rest of the norm on the other braking axis.
    const int probe = step_ == 0 ? 2 : 0, other = step_ == 0 ? 0 : 2;
    auto brake = [&](int i) { return obs.truth.v_mps[i] > 0.0 ? -1.0 : 1.0; };
    const double rest = 0.999 * tmax * std::sqrt(std::max(0.0, 1.0 - p_.probe_factor * p_.probe_factor));
    cmd[probe] = (probe == 2 ? 1.0 : brake(0)) * p_.probe_factor * tmax;
    cmd[other] = (other == 2 ? 1.0 : brake(0)) * rest;
    cmd = limit(cmd);
    // limit() clips an axis already found failed; the probe axis itself is not clipped
    // so that its failure shows.
    cmd[probe] = (probe == 2 ? 1.0 : brake(0)) * p_.probe_factor * tmax;
  } else {
    // Re-planned every replan_period_s (also after a failed attempt), at once after a
    // failure is found.
    const bool have = !plan_.r_m.empty();
    const bool due =
        t - last_plan_try_s_ >= p_.replan_period_s - 1e-9 && (!have || plan_tf_s_ - t >= p_.min_replan_tgo_s);
    if (replan_now_ || due) {
      last_plan_try_s_ = t;
      if (!plan(obs, replan_now_ || !have)) plan_ = OptimalTrajectory{};
      replan_now_ = false;
    }
    if (!plan_.r_m.empty() && t < plan_tf_s_ - 1e-9) {
      cmd = limit(track(obs) * obs.truth.m_kg);
    } else {
      ++fallbacks_;
      const Vec3& r = obs.truth.r_m;
      const Vec3& v = obs.truth.v_mps;
      const double tgo = std::max(p_.fallback.tgo_min_s, zemzev_time_to_go(r, v, obs.truth.gravity_mps2, p_.fallback));
      cmd = limit(obs.truth.m_kg * zemzev_acceleration(r, v, obs.truth.gravity_mps2, tgo, p_.fallback));
    }
  }
  last_cmd_n_ = cmd;
  last_v_ = obs.truth.v_mps;
  last_t_ = t;
  last_m_ = obs.truth.m_kg;
  ++step_;
  return cmd;
}

}  // namespace pinpoint

#include "sim/environment.hpp"

#include <cmath>

#include "sim/altimeter.hpp"
#include "common/error.hpp"

namespace pinpoint {

std::string violation_names(uint32_t bits) {
  if (bits == kViolationNone) return "none";
  std::string s;
  auto add = [&](uint32_t bit, const char* name) {
    if (bits & bit) s += (s.empty() ? "" : "+") + std::string(name);
  };
  add(kViolationGlideSlope, "glide_slope");
  add(kViolationFuelExhausted, "fuel_exhausted");
  add(kViolationTimeout, "timeout");
  add(kViolationOffTerrain, "off_terrain");
  return s;
}

Environment::Environment(const Config& config, std::shared_ptr<const Surface> surface,
                         std::vector<std::unique_ptr<Sensor>> sensors)
    : config_(config), surface_(std::move(surface)), sensors_(std::move(sensors)) {
  validate_config(config_, "environment configuration");
}

const Observation& Environment::reset(const Scenario& scenario, uint64_t noise_seed) {
  validate_scenario(scenario, "scenario " + std::to_string(scenario.id));
  scenario_ = scenario;
  const VehicleParams& veh = config_.vehicle;
  dyn_.gravity_mps2 = Vec3(0.0, 0.0, -config_.world.gravity_mps2 * scenario.g_scale);
  dyn_.exhaust_velocity_mps = veh.isp_s * veh.g0_mps2;
  engine_ = {veh.tmax_n, veh.tmin_n, scenario.failure_axis, scenario.failure_factor};
  state_.r_m = scenario.r0_m;
  state_.v_mps = scenario.v0_mps;
  state_.m_kg = veh.wet_mass_kg * scenario.m0_scale;
  m0_kg_ = state_.m_kg;
  t_s_ = 0.0;
  done_ = false;
  rng_ = Rng(noise_seed);
  info_ = StepInfo{};
  record_ = EpisodeRecord{};
  record_.scenario = scenario;
  for (auto& s : sensors_) s->reset(rng_);
  observe();
  return obs_;
}

void Environment::observe() {
  obs_.t_s = t_s_;
  obs_.truth = {state_.r_m, state_.v_mps, state_.m_kg, dyn_.gravity_mps2};
  const SensorContext ctx{state_, t_s_, *surface_};
  for (auto& s : sensors_) s->measure(ctx, rng_, obs_);
}

void Environment::finish(const State& terminal, double t_s, bool crossed, uint32_t violations) {
  done_ = true;
  state_ = terminal;
  t_s_ = t_s;
  record_.crossed = crossed;
  record_.r_f_m = terminal.r_m;
  record_.v_f_mps = terminal.v_mps;
  record_.pos_err_m = terminal.r_m.norm();
  record_.vel_err_mps = (terminal.v_mps - config_.target.v_mps).norm();
  record_.fuel_kg = m0_kg_ - terminal.m_kg;
  record_.tf_s = t_s;
  record_.violations = violations;
  record_.success =
      violations == kViolationNone && landing_success(terminal.r_m, terminal.v_mps, crossed, config_.episode);
}

namespace {
struct Propagated {
  State s;
  double t = 0.0;
  bool crossed = false;
  uint32_t violations = kViolationNone;  // only kViolationFuelExhausted here
};

// One guidance period under constant thrust from step `step` (0-based) at (s, t): RK4
// substeps, stopped at the interpolated z = 0 crossing or when the last propellant is
// burnt; the time of a full period is step + 1 periods (no drift from summing substeps).
Propagated propagate_period(State s, double t, const Vec3& thrust_n, const DynamicsParams& dyn, double m_dry,
                            const EpisodeParams& ep, int64_t step) {
  const double h = ep.dt_s / ep.rk4_substeps;
  const double mdot = thrust_n.norm() / dyn.exhaust_velocity_mps;
  Propagated p;
  for (int k = 0; k < ep.rk4_substeps; ++k) {
    double hk = h;
    bool runs_dry = false;
    if (mdot > 0.0 && s.m_kg - mdot * h <= m_dry) {
      hk = std::max(0.0, (s.m_kg - m_dry) / mdot);  // burn the last propellant, then abort
      runs_dry = true;
    }
    const State next = rk4_step(s, thrust_n, dyn, hk);
    if (next.r_m.z() <= 0.0 && s.r_m.z() > 0.0) {
      const Crossing c = interpolate_crossing(s, next, hk);
      s = c.state;
      t += c.t_s;
      p.crossed = true;
      break;
    }
    s = next;
    t += hk;
    if (runs_dry) {
      s.m_kg = m_dry;
      p.violations |= kViolationFuelExhausted;
      break;
    }
  }
  if (!p.crossed && !(p.violations & kViolationFuelExhausted)) t = static_cast<double>(step + 1) * ep.dt_s;
  p.s = s;
  p.t = t;
  return p;
}

// The path constraints at the end of a period that did not cross: the glide slope (above
// its minimum height) and the time limit.
uint32_t path_violations(const State& s, double t, const EpisodeParams& ep) {
  uint32_t v = kViolationNone;
  if (ep.glide_slope_deg > 0.0 && s.r_m.z() > ep.glide_slope_min_z_m) {
    const double horizontal = s.r_m.head<2>().norm();
    if (s.r_m.z() < std::tan(ep.glide_slope_deg * M_PI / 180.0) * horizontal) v |= kViolationGlideSlope;
  }
  if (t >= ep.max_time_s - 1e-9) v |= kViolationTimeout;
  return v;
}
}  // namespace

StepResult Environment::step(const Vec3& thrust_command_n) {
  if (done_) {
    // Stepping a finished episode is a caller bug; answer with the terminal state, no reward.
    info_ = StepInfo{};
    return {obs_, 0.0, true, info_};
  }
  const EpisodeParams& ep = config_.episode;
  info_ = StepInfo{};
  info_.thrust_n = saturate_thrust(thrust_command_n, engine_, &info_.saturated);
  const Propagated p =
      propagate_period(state_, t_s_, info_.thrust_n, dyn_, config_.vehicle.dry_mass_kg, ep, record_.steps);
  const State& s = p.s;
  const double t = p.t;
  const bool crossed = p.crossed;
  const uint32_t violations = p.violations | (crossed ? kViolationNone : path_violations(s, t, ep));
  info_.violations = violations;

  const bool ends = crossed || (violations & (kViolationFuelExhausted | kViolationTimeout)) ||
                    (violations != kViolationNone && ep.terminate_on_violation);
  const bool landed = crossed && violations == kViolationNone && record_.violations == kViolationNone &&
                      landing_success(s.r_m, s.v_mps, true, ep);
  info_.reward_terms = step_reward(s.r_m, s.v_mps, info_.thrust_n, config_.vehicle.tmax_n, landed, config_.reward);
  if (crossed || (ends && !(violations & kViolationTimeout))) {
    info_.reward_terms.terminal += terminal_shaping(s.r_m, s.v_mps, config_.target.v_mps, config_.reward);
  }
  const double reward = info_.reward_terms.total();
  record_.total_reward += reward;
  record_.steps += 1;
  record_.violations |= violations;

  if (ends) {
    const uint32_t all = record_.violations;
    finish(s, t, crossed, all);
    obs_.t_s = t_s_;
    obs_.truth = {state_.r_m, state_.v_mps, state_.m_kg, dyn_.gravity_mps2};
  } else {
    state_ = s;
    t_s_ = t;
    try {
      observe();
    } catch (const OutOfTerrainError&) {
      // The lander flew where the terrain model ends: end the episode, recorded as such.
      info_.violations |= kViolationOffTerrain;
      record_.violations |= kViolationOffTerrain;
      finish(s, t, false, record_.violations);
    }
  }
  return {obs_, reward, done_, info_};
}

std::vector<std::unique_ptr<Sensor>> default_sensors(const Config& config) {
  std::vector<std::unique_ptr<Sensor>> s;
  s.push_back(std::make_unique<RadarAltimeter>(config.altimeter, config.envelope));
  return s;
}

std::shared_ptr<const Surface> flat_surface(const Config& config) {
  return std::make_shared<FlatSurface>(-config.target.height_above_ground_m);
}

}  // namespace pinpoint

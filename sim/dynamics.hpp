// 3-DOF point-mass descent dynamics (spec §1): r'' = g + T/m, m' = -||T|| / (Isp g0),
// in the target frame (x downrange, y crossrange, z up). Thrust is held constant over a
// guidance period and integrated with fixed RK4 substeps.
#pragma once
#include "sim/vec.hpp"

namespace pinpoint {

struct State {
  Vec3 r_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  double m_kg = 0.0;
};

// What the engine can deliver in this episode. No defaults of its own: the environment
// fills it from the configuration (sim/config.hpp holds the world's defaults, once).
struct EngineLimits {
  double tmax_n = 0.0;
  double tmin_n = 0.0;
  int failure_axis = -1;        // -1: no failure; 0/1/2: x/y/z
  double failure_factor = 1.0;  // the failed axis delivers at most factor * tmax_n
};

// The thrust the engine delivers for a command: the failed axis is clipped to
// +/- factor * Tmax, then the norm is scaled into [Tmin, Tmax] keeping the direction
// (a zero command with Tmin > 0 thrusts straight up). `saturated` tells whether the
// command was changed.
Vec3 saturate_thrust(const Vec3& command_n, const EngineLimits& limits, bool* saturated);

// Filled by the environment from the configuration and the scenario (no defaults here).
struct DynamicsParams {
  Vec3 gravity_mps2 = Vec3::Zero();
  double exhaust_velocity_mps = 0.0;  // Isp * g0
};

// d/dt of (r, v, m) under constant thrust.
struct StateRate {
  Vec3 dr;
  Vec3 dv;
  double dm;
};
StateRate state_rate(const State& s, const Vec3& thrust_n, const DynamicsParams& p);

// One classical RK4 step of length h under constant thrust.
State rk4_step(const State& s, const Vec3& thrust_n, const DynamicsParams& p, double h);

// Time in [0, h] at which z crosses zero between two states h apart, from the cubic
// Hermite interpolant of z(t) through (z, vz) at both ends; and the state there
// (position Hermite, velocity from the Hermite derivative, mass linear).
struct Crossing {
  double t_s;
  State state;
};
Crossing interpolate_crossing(const State& a, const State& b, double h);

}  // namespace pinpoint

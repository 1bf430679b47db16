// pinpoint/flight/context.hpp - what the network is told besides its sensors (weight
// format 6), the one definition the executive and the trainer both call:
//   prev_command    the command output at the previous step, / Tmax (zero after reset)
//   sun_dir         the unit vector to the sun in the target frame at the exposure
//   accel_residual  the vertical acceleration the altimeter measured over the last
//                   guidance period less the one the previous command gives the nominal
//                   vehicle, in units of Tmax / mass, low-passed (AccelContext below)
// Every value is in [-1, 1] and fed as it is.
//
// Why the residual: an engine failure caps one axis at f Tmax, and it shows only as
// motion that differs from what was commanded. The altimeter's vertical velocity changes
// by 0.4-2.4 m/s over a second of full thrust on a failed vertical axis, against about
// 8 m/s of spread between descents in that input, and the recurrent policy did not learn
// to take the difference itself (docs/results.md "Teachers that act only on what shows").
// Given as a residual, a saturated failed axis reads -(1 - f) directly.
//
// Everything is float in a fixed order with bounded loops (the same bits on every target).
#pragma once

namespace pinpoint::flight {

// sqrt(x) for x >= 0 by Newton from max(x, 1) (no libm: the same bits on every target);
// 64 steps reach the root from any float's square.
inline double sqrt_newton(double x) {
  if (!(x > 0.0)) {
    return 0.0;
  }
  double y = x > 1.0 ? x : 1.0;
  for (int i = 0; i < 64; ++i) {
    y = 0.5 * (y + x / y);
  }
  return y;
}

// The nominal mass after thrust_n [N] was flown for dt_s: burnt by the rocket equation's
// rate ||T|| / (Isp g0), never below a tenth of the wet mass (the model's floor, not a
// vehicle's dry mass). The one mass model of the flight software: the context's residual
// and the monitor's navigator both burn down by it.
inline float burnt_mass(float mass_kg, const float thrust_n[3], float dt_s,
                        float exhaust_velocity_mps, float wet_mass_kg) {
  const double t2 = static_cast<double>(thrust_n[0]) * thrust_n[0] +
                    static_cast<double>(thrust_n[1]) * thrust_n[1] +
                    static_cast<double>(thrust_n[2]) * thrust_n[2];
  const auto burnt = static_cast<float>(sqrt_newton(t2)) * dt_s / exhaust_velocity_mps;
  const float floor = 0.1f * wet_mass_kg;
  return mass_kg - burnt > floor ? mass_kg - burnt : floor;
}

struct PolicyContext {
  float prev_command[3];
  float sun_dir[3];
  float accel_residual;
};

// The nominal vehicle the residual compares against (the flight software knows neither
// the dispersed mass nor gravity nor a failure): the executive's vehicle model
// (MonitorConfig's wet_mass_kg, exhaust_velocity_mps, gravity_mps2) and Tmax.
struct AccelModel {
  float wet_mass_kg;
  float exhaust_velocity_mps;
  float gravity_mps2;
  float tmax_n;
};

// The guidance period the residual differences over (the executive's kGuidancePeriodUs)
// and the low-pass: residual += alpha (r - residual) per period. alpha 0.3 (a time
// constant of 0.56 s) brings the altimeter's vz noise (0.1 m/s, 0.18 of a step's r) down
// to 0.075 and reaches 83 % of a step change within the 1 s probe of zemzev-probing.
inline constexpr float kAccelContextPeriodS = 0.2f;
inline constexpr float kAccelContextAlpha = 0.3f;

// The residual's memory: caller-owned, reset with the policy.
struct AccelContext {
  float mass_kg;      // the nominal mass burnt down by the output commands
  float prev_vz_mps;  // the last accepted vertical velocity
  float residual;     // the low-passed residual, in [-1, 1]
  bool has_prev;      // prev_vz_mps is the previous step's
};

inline void accel_context_reset(AccelContext& s, const AccelModel& m) {
  s.mass_kg = m.wet_mass_kg;
  s.prev_vz_mps = 0.0f;
  s.residual = 0.0f;
  s.has_prev = false;
}

// One guidance step, before the network runs: prev_out_n is the command output at the
// previous step (flown over the period that just ended), vz_mps the altimeter's vertical
// velocity now (vz_valid false: not usable this step; the residual then holds). Returns
// the residual the network is given this step.
inline float accel_context_step(AccelContext& s, const AccelModel& m, const float prev_out_n[3],
                                bool vz_valid, float vz_mps) {
  if (vz_valid && s.has_prev) {
    const float measured = (vz_mps - s.prev_vz_mps) * (1.0f / kAccelContextPeriodS);
    const float predicted = prev_out_n[2] / s.mass_kg - m.gravity_mps2;
    float r = (measured - predicted) * (s.mass_kg / m.tmax_n);
    r = r > 1.0f ? 1.0f : (r < -1.0f ? -1.0f : r);
    s.residual = s.residual + kAccelContextAlpha * (r - s.residual);
  }
  s.mass_kg = burnt_mass(s.mass_kg, prev_out_n, kAccelContextPeriodS, m.exhaust_velocity_mps,
                         m.wet_mass_kg);
  s.has_prev = vz_valid;
  s.prev_vz_mps = vz_valid ? vz_mps : s.prev_vz_mps;
  return s.residual;
}

// The context from the previous output command [N], the sun direction and the residual:
// the one definition of the scaling.
inline PolicyContext policy_context(const float prev_command_n[3], float tmax_n,
                                    const float sun_dir[3], float accel_residual) {
  PolicyContext c{};
  for (int i = 0; i < 3; ++i) {
    c.prev_command[i] = prev_command_n[i] / tmax_n;
    c.sun_dir[i] = sun_dir[i];
  }
  c.accel_residual = accel_residual;
  return c;
}

}  // namespace pinpoint::flight

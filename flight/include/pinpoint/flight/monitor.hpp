// pinpoint/flight/monitor.hpp - runtime assurance (the Simplex pattern, docs/icd.md §12).
//
// The network flies; an independent navigator checks it; a simple guidance takes over
// when the two part. The navigator is a Kalman filter per axis on (position, velocity):
// it propagates the thrust the executive output (nominal mass, burnt down by the rocket
// equation, and nominal gravity), fuses the altimeter on the vertical axis and, while the
// network is trusted, the network's own state read-out (StepOutput::estimate). The monitor
// tests, each step:
//   consistency  the read-out against the navigator's prediction: the innovation's chi^2
//                (6 dof) summed over a window of steps, against a limit;
//   frozen       the accepted frame's pixels bit-identical to the previous accepted
//                frame's, several steps in a row (a camera stuck while its clock runs);
//   climb        the altimeter's vertical velocity upward for several steps (a powered
//                descent never climbs: a command stuck high);
//   reach        below the height that full thrust needs to stop the descent;
//   stall        (with the map) the altimeter's vertical velocity not descending for
//                many steps while the navigator is above the target (a network that
//                lost the ground hovers until the fuel is gone);
//   weights      the weight scrub's CRC mismatch (kFaultWeights); numeric (kFaultNumeric).
// A violation sustained for latch_steps (weights and numeric at once) latches the fallback
// for the rest of the descent: ZEM/ZEV on the navigator's state. From then on the
// navigator fuses a read-out only when it passes a per-step gate (a network whose command
// went wrong, or whose weights took a harmless flip, may still see well; a lost one is
// shut out). Until the navigator has its first read-out its horizontal state is unknown
// (zero): the fallback then only brakes the descent.
//
// Everything here is float, in a fixed order, with bounded loops: the same bits on every
// target for either arithmetic of the network.
#pragma once

#include <cstdint>

#include "pinpoint/flight/policy.hpp"
#include "pinpoint/flight/trn.hpp"

namespace pinpoint::flight {

// The longest chi^2 window the state holds (MonitorConfig::window_steps <= this).
inline constexpr std::uint32_t kMonitorMaxWindow = 50;

struct MonitorConfig {
  bool enabled = false;  // off: the executive without assurance (the same bits as before)
  // The vehicle as the navigator and the fallback model it (nominal values: the flight
  // software knows neither the dispersed mass nor gravity nor an engine failure).
  float wet_mass_kg = 1500.0f;
  float exhaust_velocity_mps = 2206.5f;  // Isp g0
  float gravity_mps2 = 1.62f;            // along -z
  float target_height_m = 1000.0f;       // the target point above the ground: z = alt - this
  float target_vz_mps = -1.0f;           // the fallback's velocity at z = 0
  // Navigator noise, 1 sigma.
  float accel_sigma_mps2 = 1.0f;  // unmodelled acceleration: mass, gravity, a failed axis
  float alt_sigma_m = 30.0f;      // the altimeter as a measurement of z (terrain relief)
  float vz_sigma_mps = 0.5f;
  // The read-out's error grows with height (docs/results.md: 6 m RMS near the target,
  // 59 m and 9 m/s above 2 km): sigma = base + frac * z, z the navigator's height.
  float est_pos_sigma_m = 10.0f;
  float est_pos_sigma_frac = 0.03f;
  float est_vel_sigma_mps = 1.0f;
  float est_vel_sigma_frac = 0.004f;
  // Tests.
  std::uint32_t settle_steps = 50;   // consistency: not tested before this step (the GRU
                                     // state's first seconds; the read-out is fused)
  std::uint32_t window_steps = 10;   // consistency: chi^2 summed over this many steps
  float chi2_limit = 200.0f;         //   violation above this
  float gate_chi2 = 30.0f;           // after settling: a read-out is fused only when its
                                     //   own chi^2 is below this (6 dof; 30: 4e-5 of
                                     //   consistent read-outs refused)
  std::uint32_t frozen_steps = 50;   // identical accepted frames in a row: violation (the
                                     //   network flies through a 5 s freeze on its own)
  float climb_vz_mps = 2.0f;         // altimeter vz above this ...
  std::uint32_t climb_steps = 5;     //   ... this many steps in a row: violation
  float reach_margin = 1.0f;         // z < margin * stopping height at full thrust ...
  float reach_min_speed_mps = 5.0f;  //   ... while descending faster than this: violation
  float stall_vz_mps = -0.3f;        // altimeter vz above this ...
  std::uint32_t stall_steps = 50;    //   ... this many steps in a row ...
  float stall_min_z_m = 1.0f;        //   ... with the navigator's z above this: violation
  // Approach (only with the map): the navigator's horizontal offset can no longer be
  // flown out at the present descent rate. Per axis the least time to bring the offset
  // and velocity to rest at the target with approach_accel_mps2 (bang-bang), against the
  // time to the ground z / -vz; a violation when the longer exceeds approach_ratio times
  // it, below approach_max_z_m, descending faster than approach_min_speed_mps, more
  // than approach_min_offset_m off. The network that has lost itself flies to the ground
  // tens of metres off at a steady descent; one that steers a shallow approach slows its
  // descent (docs/results.md: no landing of the 200 test episodes comes within 0.6 of
  // the ratio).
  float approach_accel_mps2 = 3.0f;
  float approach_ratio = 2.0f;
  float approach_max_z_m = 150.0f;
  float approach_min_speed_mps = 1.5f;
  float approach_min_offset_m = 5.0f;
  // Glide slope (only with the map): the navigator's state above glide_min_z_m inside
  // glide_margin x the cone z = glide_tan x |r_xy| that the descent must keep (the
  // world's 10 deg: spec section 9.2; the network's landings of the 200 test episodes
  // keep 2.1 x it or more).
  float glide_tan = 0.17633f;  // tan(10 deg)
  float glide_margin = 1.5f;
  float glide_min_z_m = 20.0f;
  // Fuel: the propellant left (navigator mass - dry_mass_kg) below fuel_margin x what
  // stopping takes at full thrust, m (|v| + g t_stop) / exhaust velocity (an upper
  // bound of the rocket equation's).
  float dry_mass_kg = 1000.0f;
  float fuel_margin = 1.0f;
  std::uint32_t latch_steps = 3;  // consecutive violating steps that latch the fallback
  // The fallback is failure-aware: it opens with a full-thrust vertical burn of
  // fallback_probe_steps (1 s; 0: none), which brings a failed vertical axis to its cap,
  // and reads the thrust delivered from the altimeter's vz over it; a share of Tmax
  // below fallback_reveal_share is a vertical failure, and ZEM/ZEV then takes the time
  // to go whose profile keeps the vertical axis within fallback_cap_margin of that cap
  // (the simulator's zemzev-probing law on the navigator's state). ZEM/ZEV blind to the
  // failure brakes too late for a vertical failure with f below about 0.6.
  // No probe when the fallback takes over below fallback_probe_min_z_m: so near the
  // ground the braking it would reveal is the landing's own, and a full-thrust burn
  // there lifts the vehicle off its approach.
  std::uint32_t fallback_probe_steps = 5;
  float fallback_probe_min_z_m = 200.0f;
  float fallback_reveal_share = 0.9f;
  float fallback_cap_margin = 0.95f;
  // Terrain-relative navigation (trn.hpp), with a map given to init(): the navigator
  // starts from the planned entry state (the prior below: the default world's
  // initial-condition box, its centre and uniform sigmas), fuses the matcher's fixes and
  // the altimeter over the map's ground, and only tests the read-out, never fuses it
  // (the check is then independent of the network).
  TrnConfig trn;
  float prior_r_m[3] = {1750.0f, 0.0f, 2350.0f};
  float prior_r_sigma_m[3] = {144.3f, 144.3f, 86.6f};
  float prior_v_mps[3] = {-90.0f, 0.0f, -25.0f};
  float prior_v_sigma_mps[3] = {5.77f, 17.3f, 2.89f};
  float fix_gate_chi2 = 13.8f;    // a fix whose innovation's chi^2 (2 dof) exceeds this is refused
  float map_alt_sigma_m = 10.0f;  // the altimeter over the map's ground as a measurement of z
};

// Why the fallback flies (StepOutput::assurance: the violations of the latching step).
enum MonitorReason : std::uint32_t {
  kMonWeights = 1u << 0,      // the weight scrub found the blob changed
  kMonNumeric = 1u << 1,      // the network produced a non-finite action
  kMonConsistency = 1u << 2,  // the read-out parted from the navigator
  kMonFrozen = 1u << 3,       // the camera repeats one frame
  kMonClimb = 1u << 4,        // the vehicle climbs
  kMonReach = 1u << 5,        // full thrust no longer stops the descent in time
  kMonStall = 1u << 6,        // the descent stalls above the target
  kMonApproach = 1u << 7,     // the approach can no longer fly out its offset
  kMonGlide = 1u << 8,        // the descent nears the glide-slope cone
  kMonFuel = 1u << 9,         // the propellant left no longer stops the vehicle
};
inline constexpr unsigned kMonitorReasonCount = 10;

// The name of reason bit b (0 .. kMonitorReasonCount - 1) as telemetry and records spell
// it; nullptr for another bit.
constexpr const char* monitor_reason_name(unsigned b) {
  constexpr const char* kNames[kMonitorReasonCount] = {
      "weights", "numeric", "consistency", "frozen", "climb",
      "reach",   "stall",   "approach",    "glide",  "fuel"};
  return b < kMonitorReasonCount ? kNames[b] : nullptr;
}

// One axis of the navigator: x = (position, velocity), P its covariance (p00, p01, p11).
struct NavAxis {
  float r, v;
  float p00, p01, p11;
};

struct Navigator {
  NavAxis axis[3];
  float mass_kg;
  bool initialised;  // has had its first read-out or starts from the prior (before:
                     // horizontal unknown, zero)
};

struct MonitorState {
  Navigator nav;
  float chi2[kMonitorMaxWindow];  // the last window_steps innovations' chi^2 (ring)
  std::uint32_t chi2_next;
  std::uint32_t chi2_count;
  std::uint32_t last_frame_crc;
  bool has_frame_crc;
  std::uint32_t frozen_run;
  std::uint32_t climb_run;
  std::uint32_t stall_run;
  std::uint32_t violation_run;
  std::uint32_t latched;      // MonitorReason bits of the latching step (0: network flies)
  std::uint32_t switch_step;  // the step() call (from 1 since reset) that latched
  // The fallback's probe: its steps flown, the altimeter's vz when it began (with whether
  // the samples were sound), and the vertical cap it found (0: none, or not yet known).
  std::uint32_t probe_steps;
  float probe_vz0_mps;
  bool probe_valid;
  float fallback_cap_n;
  // Terrain-relative navigation: the map (nullptr: none), the last frame's fix and the
  // fixes fused since reset, the matcher's working memory.
  const TrnMapBlob* map;
  TrnFix last_fix;
  std::uint32_t fixes_fused;
  std::uint32_t last_nav_crc;  // CRC-32 of the last frame matched: a repeat is not matched
  bool has_nav_crc;            //   again (a frozen camera would pin the fix to the past)
  TrnScratch trn;
};

bool monitor_config_valid(const MonitorConfig& m);
// map: the terrain-relative navigation map (validated by init()), or nullptr.
void monitor_reset(MonitorState& s, const MonitorConfig& m, const TrnMapBlob* map = nullptr);

// The navigator, exposed for tests and the ground's reference check.
void nav_predict(Navigator& n, const float thrust_n[3], const MonitorConfig& m, float dt_s);
// Fuses (z = altitude - target_height, vz) on the vertical axis; with a map, z = the map's
// ground under the estimate + altitude (sigma map_alt_sigma_m).
void nav_update_altimeter(Navigator& n, float altitude_m, float vz_mps, const MonitorConfig& m,
                          const TrnMapBlob* map = nullptr);
// Locates the frame on the map around the navigator's estimate and fuses the fix when
// its innovation passes fix_gate_chi2; returns whether it did (the fix in s.last_fix).
bool nav_update_trn(MonitorState& s, const MonitorConfig& m, const float* pixels);
// The read-out's chi^2 against the navigator (6 dof); fuses it when `fuse`.
// The read-out's sigma at the navigator's height.
float nav_update_estimate(Navigator& n, const StateEstimate& e, const MonitorConfig& m, bool fuse);

// ZEM/ZEV's time to go (the smallest positive root of the free-final-time quartic, as the
// simulator's zemzev_time_to_go: a geometric scan, then bisection; bounded loops) and the
// fallback's thrust command on the navigator's state, norm-limited to tmax_n.
float fallback_time_to_go(const Navigator& n, const MonitorConfig& m);
void fallback_thrust(const Navigator& n, const MonitorConfig& m, float tmax_n, float thrust_n[3]);
// ZEM/ZEV's command for a given time to go, norm-limited to tmax_n.
void fallback_thrust_for(const Navigator& n, const MonitorConfig& m, float tgo_s, float tmax_n,
                         float thrust_n[3]);
// The time to go whose linear profile keeps the vertical thrust within cap_margin x
// cap_n: the root when it does; else, on a geometric grid of 0.5 .. 4 x the root (2 %
// apart, 106 points), the one of least energy that does, or the one of least excess
// (the simulator's zemzev_capped_time_to_go, in float).
float fallback_capped_time_to_go(const Navigator& n, const MonitorConfig& m, float cap_n);
// The least time to bring one axis from offset r and velocity v (target at 0) to rest at
// 0 with |acceleration| <= a (a > 0): accelerate towards it, then brake, or, when it
// cannot stop short, brake through and come back.
float approach_axis_time(float r, float v, float a);
// Whether the approach test (MonitorConfig::approach_*) fails on the navigator's state.
bool approach_violated(const Navigator& n, const MonitorConfig& m);
// Whether the glide-slope and fuel tests (MonitorConfig::glide_*, fuel_margin) fail on
// the navigator's state (tmax_n: the executive's thrust ceiling).
bool glide_violated(const Navigator& n, const MonitorConfig& m);
bool fuel_violated(const Navigator& n, const MonitorConfig& m, float tmax_n);

// What the executive hands the monitor each step.
struct MonitorInputs {
  bool weights_fault;  // kFaultWeights this step
  bool numeric_fault;  // kFaultNumeric this step
  bool altimeter_ok;   // no altimeter fault: altitude and vz may be used
  float altitude_m, vz_mps;
  float tmax_n;               // the executive's thrust ceiling
  const float* frame_pixels;  // the accepted frame the network stepped on, or nullptr
  const float* nav_pixels;    // this step's frame when it passed its own checks (the
                              // navigator matches it whether the network ran or not), or nullptr
  const StateEstimate* estimate;  // this step's read-out, or nullptr
  std::uint32_t step;             // step() calls since reset
};
// Runs the tests of one step and latches; returns true when the fallback flies.
bool monitor_step(MonitorState& s, const MonitorConfig& m, const MonitorInputs& in);
// The latched fallback's command of this step: the probe, then ZEM/ZEV, capped when the
// probe found a vertical failure. period_s: the guidance period.
void fallback_step(MonitorState& s, const MonitorConfig& m, const MonitorInputs& in, float period_s,
                   float thrust_n[3]);

}  // namespace pinpoint::flight

// One episode's initial conditions and dispersions (spec §2, §3): drawn from the
// configuration's box with a caller-owned Rng, or read row by row from a scenario CSV
// with the header  id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor
// (failure_axis -1 = none, 0/1/2 = x/y/z; failure_factor scales that axis's thrust).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "common/rng.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

struct Scenario {
  int64_t id = 0;
  Vec3 r0_m = Vec3::Zero();
  Vec3 v0_mps = Vec3::Zero();
  double g_scale = 1.0;   // gravity = g_scale * nominal
  double m0_scale = 1.0;  // initial mass = m0_scale * wet mass
  int failure_axis = -1;
  double failure_factor = 1.0;
};

// Draws a scenario: r0, v0 uniform in the box, gravity and mass uniform within their
// fractions, and with failure_probability a failure on a uniformly chosen axis.
Scenario sample_scenario(const Config& config, Rng& rng, int64_t id);

// The episodes of a batch: episode i uses Rng(derive_seed(seed, i)) (stream 0 of it).
std::vector<Scenario> sample_scenarios(const Config& config, uint64_t seed, int64_t count);
// Episode `index` (>= 0) of that batch alone, without drawing the ones before it.
Scenario batch_scenario(const Config& config, uint64_t seed, int64_t index);

extern const char* const kScenarioHeader;

// Reads a scenario CSV; throws InputError naming the file, line, column and value for a
// wrong header, a missing or extra column, a non-numeric or out-of-range value.
std::vector<Scenario> read_scenarios_csv(const std::string& path);
// Physical bounds of a scenario's initial state (those of the configuration's
// initial.r_*_m / v_*_mps ranges; a scenario file's descents start at least 1 m above
// the target).
inline constexpr double kScenarioMaxPosM = 1e6;
inline constexpr double kScenarioMaxSpeedMps = 1e4;
inline constexpr double kScenarioMinAltitudeM = 1.0;
// Checks one scenario against the physics (finite state within the position and speed
// bounds above, z > 0, positive scales, failure fields in range, id >= 0).
void validate_scenario(const Scenario& s, const std::string& where);
// The scenario columns as CSV text (no newline), in header order.
std::string scenario_csv_fields(const Scenario& s);

}  // namespace pinpoint

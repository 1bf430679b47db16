// Configuration of the world: vehicle, dispersions, initial-condition box, target,
// reward, episode rules and sensors. The member initialisers ARE the embedded defaults
// (spec values); a plain-text TOML file overrides any subset of them, and every run
// writes the full configuration it used next to its results (to_toml()).
#pragma once
#include <cstdint>
#include <string>

#include "sim/vec.hpp"

namespace pinpoint {

struct VehicleParams {
  double wet_mass_kg = 1500.0;  // nominal initial mass (dispersed by DispersionParams)
  double dry_mass_kg = 1000.0;  // propellant is exhausted at this mass
  double isp_s = 225.0;
  double g0_mps2 = 9.80665;     // standard gravity in the rocket equation
  double tmax_n = 6000.0;       // thrust norm ceiling
  double tmin_n = 0.0;          // thrust norm floor (0: the engine may throttle to zero)
};

struct WorldParams {
  double gravity_mps2 = 1.62;   // nominal lunar gravity magnitude, acting along -z
};

struct DispersionParams {
  double gravity_frac = 0.05;        // gravity uniform in +/- this fraction of nominal
  double mass_frac = 0.05;           // initial mass uniform in +/- this fraction
  double failure_probability = 0.5;  // share of episodes with an engine failure
  double failure_factor_min = 0.5;   // the failed axis keeps f * Tmax, f uniform in
  double failure_factor_max = 0.9;   //   [min, max]
};

// Initial-condition box, sampled uniformly per axis (spec §3).
struct InitialBox {
  Vec3 r_min_m{1500.0, -250.0, 2200.0};
  Vec3 r_max_m{2000.0, 250.0, 2500.0};
  Vec3 v_min_mps{-100.0, -30.0, -30.0};
  Vec3 v_max_mps{-80.0, 30.0, -20.0};
};

struct TargetParams {
  Vec3 v_mps{0.0, 0.0, -1.0};          // target velocity at the z = 0 crossing
  double height_above_ground_m = 1000.0;  // the target point lies this far above the surface
};

// Shaped reward of spec §7. The thrust term uses ||T|| / Tmax (normalised to [0, 1]).
struct RewardParams {
  double v0_mps = 100.0;
  double tau1_s = 20.0;
  double tau2_s = 100.0;
  double alpha = -0.01;
  double beta = -0.05;
  double eta = 0.01;
  double kappa = 10.0;
  double switch_altitude_m = 5.0;  // r_hat / v_hat / tau switch at this z
};

struct EpisodeParams {
  double dt_s = 0.2;               // guidance period (5 Hz)
  int rk4_substeps = 4;            // RK4 steps per guidance period
  double max_time_s = 200.0;       // abort (violation "timeout") after this time
  // Glide slope: the lander stays inside the cone z >= tan(angle) * ||r_xy|| above the
  // target. Checked only while z > glide_slope_min_z_m, where the cone is meaningful.
  double glide_slope_deg = 10.0;
  double glide_slope_min_z_m = 20.0;
  bool terminate_on_violation = true;
  double r_lim_m = 5.0;            // success: ||r_f|| < r_lim ...
  double v_lim_mps = 2.0;          // ... and ||v_f|| < v_lim at the z = 0 crossing
};

struct AltimeterParams {
  double alt_sigma_m = 0.0;        // white Gaussian noise on altitude
  double alt_sigma_frac = 0.0;     // plus this fraction of the altitude (1-sigma)
  double vz_sigma_mps = 0.0;       // white Gaussian noise on vertical velocity
  double max_range_m = 10000.0;    // beyond this the sample is flagged invalid
};

struct Config {
  VehicleParams vehicle;
  WorldParams world;
  DispersionParams dispersion;
  InitialBox initial;
  TargetParams target;
  RewardParams reward;
  EpisodeParams episode;
  AltimeterParams altimeter;
};

// Parses TOML text (`source` names it in errors) over the defaults. Unknown sections
// or keys, wrong types and out-of-range values raise InputError naming source, key
// and value.
Config parse_config(const std::string& toml_text, const std::string& source);
Config load_config(const std::string& path);
// Checks ranges and consistency; throws InputError naming `source` and the field.
void validate_config(const Config& config, const std::string& source);
// The complete configuration as TOML; parse_config(to_toml(c)) reproduces c exactly.
std::string to_toml(const Config& config);

}  // namespace pinpoint

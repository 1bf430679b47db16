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
  double g0_mps2 = 9.80665;  // standard gravity in the rocket equation
  double tmax_n = 6000.0;    // thrust norm ceiling
  double tmin_n = 0.0;       // thrust norm floor (0: the engine may throttle to zero)
};

struct WorldParams {
  double gravity_mps2 = 1.62;  // nominal lunar gravity magnitude, acting along -z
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
  Vec3 v_mps{0.0, 0.0, -1.0};             // target velocity at the z = 0 crossing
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
  // Optional terminal shaping (not in the spec; 0 = the spec's reward): at an episode end
  // by the z crossing, the glide slope or propellant exhaustion the reward adds
  //   -(w_r min(||r||, cap_r) + w_v min(||v - v_target||, cap_v)),
  // a dense signal on exactly the terminal errors the results report. Truncations
  // (timeout, terrain edge) get none: the trainer bootstraps them.
  double terminal_pos_weight = 0.0;  // per m
  double terminal_vel_weight = 0.0;  // per m/s
  double terminal_pos_cap_m = 100.0;
  double terminal_vel_cap_mps = 50.0;
};

struct EpisodeParams {
  double dt_s = 0.2;          // guidance period (5 Hz)
  int rk4_substeps = 4;       // RK4 steps per guidance period
  double max_time_s = 200.0;  // abort (violation "timeout") after this time
  // Glide slope: the lander stays inside the cone z >= tan(angle) * ||r_xy|| above the
  // target. Checked only while z > glide_slope_min_z_m, where the cone is meaningful.
  double glide_slope_deg = 10.0;
  double glide_slope_min_z_m = 20.0;
  bool terminate_on_violation = true;
  double r_lim_m = 5.0;    // success: ||r_f|| < r_lim ...
  double v_lim_mps = 2.0;  // ... and ||v_f|| < v_lim at the z = 0 crossing
};

struct AltimeterParams {
  double alt_sigma_m = 0.0;      // white Gaussian noise on altitude
  double alt_sigma_frac = 0.0;   // plus this fraction of the altitude (1-sigma)
  double vz_sigma_mps = 0.0;     // white Gaussian noise on vertical velocity
  double max_range_m = 10000.0;  // beyond this the sample is flagged invalid
  double bias_frac = 0.0;        // constant scale-factor error: altitude x (1 + bias_frac)
};

// The ground under the descent (sim/terrain/). "procedural": the seeded lunar terrain,
// sized from the camera's field of view over the initial-condition box plus margin_m.
// "dtm": a real elevation model read with GDAL from dtm_path; its centre (plus the
// offsets) lies under the target and its mean height at -target.height_above_ground_m.
struct TerrainParams {
  std::string source = "procedural";  // "procedural" or "dtm"
  std::string dtm_path;               // GDAL-readable raster (source = "dtm")
  int seed = 1;                       // procedural terrain seed (deterministic)
  double post_m = 2.0;                // post spacing [m] (procedural; DTMs keep theirs)
  // 1.5 km: a descent that overshoots the target by a kilometre still flies over terrain
  // (a learning policy must reach the ground to learn from the landing; with 300 m the
  // early image policies all left the map at ~25 s and never did).
  double margin_m = 1500.0;      // extra terrain beyond the widest footprint [m]
  double crater_density = 0.05;  // K of the crater SFD N(>D) = K D^-2 per m^2 (D in m)
  double crater_max_diameter_m = 1200.0;
  double roughness_m = 8.0;      // RMS of the fractal relief at 1 km wavelength [m]
  bool boulders = true;          // ejecta blocks around fresh craters
  bool albedo_variation = true;  // brighter ejecta of fresh craters
  double dtm_offset_x_m = 0.0;   // target position relative to the DTM centre [m]
  double dtm_offset_y_m = 0.0;
};

// The down-looking camera of spec §4 (sim/camera/). Sun azimuth is measured in the
// target frame from +x (downrange) towards +y; elevation above the horizon.
struct CameraParams {
  bool enabled = true;
  int size = 16;  // N x N pixels
  double focal_mm = 50.0;
  double sensor_mm = 36.0;  // square sensor width
  double sun_elevation_deg = 30.0;
  double sun_azimuth_deg = 150.0;
  double exposure = 0.5;                       // flat ground of mean albedo at nadir maps to this value
                                               // (so the normal albedo itself cancels out)
  double noise_sigma = 0.0;                    // white Gaussian pixel noise (1-sigma, in [0, 1] units)
  std::string renderer = "fast";               // "fast" (radiance map + SAT) or "reference" (Embree)
  int reference_samples = 8;                   // reference path: n x n stratified samples per pixel
  std::string photometry = "lommel-seeliger";  // or "lambert", "lunar-lambert" (photometry.hpp)
};

// Terrain-relative navigation (nav/): the map-relative localisation of camera frames and
// the Kalman filter that guidance "trn-zemzev" flies. Only that guidance reads it.
struct NavParams {
  int map_levels = 7;               // reference-map pyramid: 2^l posts per pixel, l = 0..levels-1
  double search_sigmas = 3.0;       // search window half-width, in sigmas of the predicted position
  int max_search_px = 24;           // a wider window moves to a coarser map level
  int max_template_px = 64;         // the finest map level whose template (the frame on map pixels) fits this side
  double min_peak = 0.5;            // NCC peak below this: no fix
  double min_contrast = 2e-3;       // map window standard deviation below this: no fix (texture-less)
  double fix_sigma_floor_px = 0.1;  // fix 1-sigma never below this many map pixels
  double fix_sigma_scale =
      4.0;  // multiplies the sigma derived from the correlation peak (4: measured at 16 px, the default camera)
  double accel_sigma_mps2 = 0.3;    // filter process noise: white acceleration (thrust, mass, gravity errors)
  double alt_sigma_m = 1.0;         // altimeter altitude 1-sigma the filter assumes (added to the map's height error)
  double vz_sigma_mps = 0.1;        // altimeter vertical-speed 1-sigma the filter assumes
  double gate_chi2 = 13.8;          // fixes whose Mahalanobis distance^2 exceeds this are rejected (99.9 %, 2 dof)
  double terminal_descent_m = 0.0;  // trn-zemzev: below this estimated z, hold the target velocity to the crossing
  double terminal_xy_m =
      3.0;  // trn guidance: below this estimated z, null the horizontal velocity only (no position chase)
  // The sun the reference map is shaded for: 0 = the flight's own (camera.sun_*, the map
  // a mission plans for the landing time); > 0 = this elevation with map_sun_azimuth_deg
  // (e.g. the nominal sun, when the flight's differs from the plan).
  double map_sun_elevation_deg = 0.0;
  double map_sun_azimuth_deg = 150.0;
};

// The operating envelope (docs/specification.md §9): conditions drawn once per episode
// from the episode's noise stream, around the nominal camera and altimeter above. The
// defaults are all zero: every episode flies the nominal conditions and no value is
// drawn, so the noise stream (and every result) is that of a configuration without
// this table. Training randomises them; evaluation and `pinpoint sweep` fix them.
struct EnvelopeParams {
  // Sun elevation uniform in [nominal - below, nominal + above], azimuth in nominal +/-
  // spread. The fast renderer shades the terrain once per sun (a radiance map, ~4 s and
  // ~80 MB each), so the drawn sun is the nearest node of a grid of sun_elevation_steps x
  // sun_azimuth_steps suns spanning the range (the reference renderer takes it exactly).
  double sun_elevation_below_deg = 0.0;
  double sun_elevation_above_deg = 0.0;
  double sun_azimuth_spread_deg = 0.0;
  int sun_elevation_steps = 8;
  int sun_azimuth_steps = 7;
  // true: every node of the grid equally likely. false: the sun uniform in the range and
  // then its nearest node, which gives the edge nodes half an inner node's share of the
  // episodes and the corners a quarter (the lowest sun among them).
  bool sun_draw_nodes = false;
  double gain_spread = 0.0;           // camera gain uniform in 1 +/- this (multiplies the exposure)
  double noise_sigma_max = 0.0;       // extra pixel noise, 1-sigma uniform in [0, this]
  double boresight_sigma_deg = 0.0;   // camera misalignment, per axis N(0, this), constant per episode
  double boresight_jitter_deg = 0.0;  // plus a first-order Gauss-Markov jitter of this 1-sigma per axis
  double boresight_jitter_tau_s = 10.0;
  double altimeter_bias_frac_sigma = 0.0;  // altimeter scale-factor error N(0, this) per episode
  double altimeter_bias_m_sigma = 0.0;     // altimeter offset N(0, this) [m] per episode
  bool sun_varies() const {
    return sun_elevation_below_deg > 0.0 || sun_elevation_above_deg > 0.0 || sun_azimuth_spread_deg > 0.0;
  }
  bool camera_varies() const {
    return sun_varies() || gain_spread > 0.0 || noise_sigma_max > 0.0 || boresight_sigma_deg > 0.0 ||
           boresight_jitter_deg > 0.0;
  }
  bool altimeter_varies() const { return altimeter_bias_frac_sigma > 0.0 || altimeter_bias_m_sigma > 0.0; }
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
  TerrainParams terrain;
  CameraParams camera;
  NavParams nav;
  EnvelopeParams envelope;
};

// Parses TOML text (`source` names it in errors) over the defaults. Unknown sections
// or keys, wrong types and out-of-range values raise InputError naming source, key
// and value.
Config parse_config(const std::string& toml_text, const std::string& source);
// Sections of the same file that other modules own and check ([train]: ground/train);
// parse_config() passes over them.
bool is_foreign_config_section(const std::string& section);
Config load_config(const std::string& path);
// `base` with one key set: key "section.name", value as TOML text (1.5, true, "fast");
// InputError naming `source`, the key and the value when either is not the table's.
Config with_config_value(const Config& base, const std::string& key, const std::string& value,
                         const std::string& source);
// Checks ranges and consistency; throws InputError naming `source` and the field.
void validate_config(const Config& config, const std::string& source);
// The complete configuration as TOML; parse_config(to_toml(c)) reproduces c exactly.
std::string to_toml(const Config& config);

}  // namespace pinpoint

#include "sim/config.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "common/format.hpp"
#include "common/toml_table.hpp"

namespace pinpoint {
namespace {

// One row per configurable field: where it lives, its TOML name and its legal range.
// Parsing, validation and writing all walk this one table (common/toml_table.hpp).
struct Range {
  double lo;
  double hi;
};

constexpr double kInf = kTomlInf;

TomlTable<Config> make_table() {
  TomlTable<Config> t;
  auto real = [&t](const char* s, const char* k, std::function<double&(Config&)> g, Range r, const char* doc) {
    t.real(s, k, std::move(g), r.lo, r.hi, doc);
  };
  auto integer = [&t](const char* s, const char* k, std::function<int&(Config&)> g, Range r, const char* doc) {
    t.integer(s, k, std::move(g), r.lo, r.hi, doc);
  };
  auto boolean = [&t](const char* s, const char* k, std::function<bool&(Config&)> g, const char* doc) {
    t.boolean(s, k, std::move(g), doc);
  };
  auto text = [&t](const char* s, const char* k, std::function<std::string&(Config&)> g, const char* doc) {
    t.text(s, k, std::move(g), doc);
  };
  auto vector = [&t](const char* s, const char* k, std::function<double*(Config&)> g, Range r, const char* doc) {
    t.vector3(s, k, std::move(g), r.lo, r.hi, doc);
  };
  // clang-format off
  real("vehicle", "wet_mass_kg", [](Config& c) -> double& { return c.vehicle.wet_mass_kg; }, {1e-3, kInf}, "nominal initial mass [kg]");
  real("vehicle", "dry_mass_kg", [](Config& c) -> double& { return c.vehicle.dry_mass_kg; }, {1e-3, kInf}, "mass at propellant exhaustion [kg]");
  real("vehicle", "isp_s", [](Config& c) -> double& { return c.vehicle.isp_s; }, {1e-3, kInf}, "specific impulse [s]");
  real("vehicle", "g0_mps2", [](Config& c) -> double& { return c.vehicle.g0_mps2; }, {1e-3, kInf}, "standard gravity of the rocket equation [m/s^2]");
  real("vehicle", "tmax_n", [](Config& c) -> double& { return c.vehicle.tmax_n; }, {1e-3, kInf}, "thrust norm ceiling [N]");
  real("vehicle", "tmin_n", [](Config& c) -> double& { return c.vehicle.tmin_n; }, {0, kInf}, "thrust norm floor [N], 0 = none");
  real("world", "gravity_mps2", [](Config& c) -> double& { return c.world.gravity_mps2; }, {0, kInf}, "nominal gravity magnitude along -z [m/s^2]");
  real("dispersion", "gravity_frac", [](Config& c) -> double& { return c.dispersion.gravity_frac; }, {0, 0.99}, "gravity uniform within +/- this fraction");
  real("dispersion", "mass_frac", [](Config& c) -> double& { return c.dispersion.mass_frac; }, {0, 0.99}, "initial mass uniform within +/- this fraction");
  real("dispersion", "failure_probability", [](Config& c) -> double& { return c.dispersion.failure_probability; }, {0, 1}, "share of episodes with an engine failure");
  real("dispersion", "failure_factor_min", [](Config& c) -> double& { return c.dispersion.failure_factor_min; }, {0, 1}, "lowest thrust factor of the failed axis");
  real("dispersion", "failure_factor_max", [](Config& c) -> double& { return c.dispersion.failure_factor_max; }, {0, 1}, "highest thrust factor of the failed axis");
  vector("initial", "r_min_m", [](Config& c) -> double* { return c.initial.r_min_m.data(); }, {-1e6, 1e6}, "initial position box, lower corner [m]");
  vector("initial", "r_max_m", [](Config& c) -> double* { return c.initial.r_max_m.data(); }, {-1e6, 1e6}, "initial position box, upper corner [m]");
  vector("initial", "v_min_mps", [](Config& c) -> double* { return c.initial.v_min_mps.data(); }, {-1e4, 1e4}, "initial velocity box, lower corner [m/s]");
  vector("initial", "v_max_mps", [](Config& c) -> double* { return c.initial.v_max_mps.data(); }, {-1e4, 1e4}, "initial velocity box, upper corner [m/s]");
  vector("target", "v_mps", [](Config& c) -> double* { return c.target.v_mps.data(); }, {-1e3, 1e3}, "target velocity at the z = 0 crossing [m/s]");
  real("target", "height_above_ground_m", [](Config& c) -> double& { return c.target.height_above_ground_m; }, {0, 1e5}, "height of the target point above the surface [m]");
  real("reward", "v0_mps", [](Config& c) -> double& { return c.reward.v0_mps; }, {0, kInf}, "v0 of the velocity field [m/s]");
  real("reward", "tau1_s", [](Config& c) -> double& { return c.reward.tau1_s; }, {1e-6, kInf}, "tau above the switch altitude [s]");
  real("reward", "tau2_s", [](Config& c) -> double& { return c.reward.tau2_s; }, {1e-6, kInf}, "tau below the switch altitude [s]");
  real("reward", "alpha", [](Config& c) -> double& { return c.reward.alpha; }, {-kInf, kInf}, "weight of ||v - v_targ||");
  real("reward", "beta", [](Config& c) -> double& { return c.reward.beta; }, {-kInf, kInf}, "weight of ||T|| / Tmax");
  real("reward", "eta", [](Config& c) -> double& { return c.reward.eta; }, {-kInf, kInf}, "constant reward per step");
  real("reward", "kappa", [](Config& c) -> double& { return c.reward.kappa; }, {-kInf, kInf}, "terminal bonus of a successful landing");
  real("reward", "switch_altitude_m", [](Config& c) -> double& { return c.reward.switch_altitude_m; }, {0, kInf}, "z where r_hat, v_hat and tau switch [m]");
  real("reward", "terminal_pos_weight", [](Config& c) -> double& { return c.reward.terminal_pos_weight; }, {0, kInf}, "terminal shaping per m of ||r|| (0 = spec reward)");
  real("reward", "terminal_vel_weight", [](Config& c) -> double& { return c.reward.terminal_vel_weight; }, {0, kInf}, "terminal shaping per m/s of ||v - v_target|| (0 = spec reward)");
  real("reward", "terminal_pos_cap_m", [](Config& c) -> double& { return c.reward.terminal_pos_cap_m; }, {0, kInf}, "terminal position error counted up to this [m]");
  real("reward", "terminal_vel_cap_mps", [](Config& c) -> double& { return c.reward.terminal_vel_cap_mps; }, {0, kInf}, "terminal velocity error counted up to this [m/s]");
  real("episode", "dt_s", [](Config& c) -> double& { return c.episode.dt_s; }, {1e-4, 10}, "guidance period [s]");
  integer("episode", "rk4_substeps", [](Config& c) -> int& { return c.episode.rk4_substeps; }, {1, 1000}, "RK4 steps per guidance period");
  real("episode", "max_time_s", [](Config& c) -> double& { return c.episode.max_time_s; }, {1e-3, 1e5}, "episode time limit [s]");
  real("episode", "glide_slope_deg", [](Config& c) -> double& { return c.episode.glide_slope_deg; }, {0, 89.9}, "glide-slope cone elevation angle [deg], 0 = off");
  real("episode", "glide_slope_min_z_m", [](Config& c) -> double& { return c.episode.glide_slope_min_z_m; }, {0, kInf}, "glide slope checked only above this z [m]");
  boolean("episode", "terminate_on_violation", [](Config& c) -> bool& { return c.episode.terminate_on_violation; }, "end the episode at a constraint violation");
  real("episode", "r_lim_m", [](Config& c) -> double& { return c.episode.r_lim_m; }, {0, kInf}, "success: terminal ||r|| below this [m]");
  real("episode", "v_lim_mps", [](Config& c) -> double& { return c.episode.v_lim_mps; }, {0, kInf}, "success: terminal ||v|| below this [m/s]");
  real("altimeter", "alt_sigma_m", [](Config& c) -> double& { return c.altimeter.alt_sigma_m; }, {0, 1e4}, "altitude noise, 1-sigma [m]");
  real("altimeter", "alt_sigma_frac", [](Config& c) -> double& { return c.altimeter.alt_sigma_frac; }, {0, 1}, "altitude noise proportional to altitude, 1-sigma");
  real("altimeter", "vz_sigma_mps", [](Config& c) -> double& { return c.altimeter.vz_sigma_mps; }, {0, 1e3}, "vertical velocity noise, 1-sigma [m/s]");
  real("altimeter", "max_range_m", [](Config& c) -> double& { return c.altimeter.max_range_m; }, {1, 1e6}, "largest valid altitude [m]");
  real("altimeter", "bias_frac", [](Config& c) -> double& { return c.altimeter.bias_frac; }, {-0.5, 0.5}, "constant altitude scale-factor error (altitude x (1 + this))");
  text("terrain", "source", [](Config& c) -> std::string& { return c.terrain.source; }, "\"procedural\" or \"dtm\"");
  text("terrain", "dtm_path", [](Config& c) -> std::string& { return c.terrain.dtm_path; }, "GDAL-readable DTM (source = \"dtm\")");
  integer("terrain", "seed", [](Config& c) -> int& { return c.terrain.seed; }, {0, 2147483647}, "procedural terrain seed");
  real("terrain", "post_m", [](Config& c) -> double& { return c.terrain.post_m; }, {0.25, 100}, "procedural post spacing [m]");
  real("terrain", "margin_m", [](Config& c) -> double& { return c.terrain.margin_m; }, {0, 1e5}, "terrain beyond the widest camera footprint [m]");
  real("terrain", "crater_density", [](Config& c) -> double& { return c.terrain.crater_density; }, {0, 1}, "K of the crater SFD N(>D) = K D^-2 per m^2");
  real("terrain", "crater_max_diameter_m", [](Config& c) -> double& { return c.terrain.crater_max_diameter_m; }, {1, 1e5}, "largest crater diameter [m]");
  real("terrain", "roughness_m", [](Config& c) -> double& { return c.terrain.roughness_m; }, {0, 1e3}, "fractal relief RMS at 1 km wavelength [m]");
  boolean("terrain", "boulders", [](Config& c) -> bool& { return c.terrain.boulders; }, "ejecta blocks around fresh craters");
  boolean("terrain", "albedo_variation", [](Config& c) -> bool& { return c.terrain.albedo_variation; }, "brighter ejecta of fresh craters");
  real("terrain", "dtm_offset_x_m", [](Config& c) -> double& { return c.terrain.dtm_offset_x_m; }, {-1e6, 1e6}, "target x relative to the DTM centre [m]");
  real("terrain", "dtm_offset_y_m", [](Config& c) -> double& { return c.terrain.dtm_offset_y_m; }, {-1e6, 1e6}, "target y relative to the DTM centre [m]");
  boolean("camera", "enabled", [](Config& c) -> bool& { return c.camera.enabled; }, "render camera frames into the observation");
  integer("camera", "size", [](Config& c) -> int& { return c.camera.size; }, {1, 512}, "image size N (N x N pixels)");
  real("camera", "focal_mm", [](Config& c) -> double& { return c.camera.focal_mm; }, {1, 1e4}, "focal length [mm]");
  real("camera", "sensor_mm", [](Config& c) -> double& { return c.camera.sensor_mm; }, {0.1, 1e3}, "square sensor width [mm]");
  real("camera", "sun_elevation_deg", [](Config& c) -> double& { return c.camera.sun_elevation_deg; }, {0.5, 90}, "sun elevation above the horizon [deg]");
  real("camera", "sun_azimuth_deg", [](Config& c) -> double& { return c.camera.sun_azimuth_deg; }, {-360, 360}, "sun azimuth from +x towards +y [deg]");
  real("camera", "exposure", [](Config& c) -> double& { return c.camera.exposure; }, {1e-3, 1}, "pixel value of flat mean-albedo ground at nadir");
  real("camera", "noise_sigma", [](Config& c) -> double& { return c.camera.noise_sigma; }, {0, 1}, "pixel noise, 1-sigma");
  text("camera", "renderer", [](Config& c) -> std::string& { return c.camera.renderer; }, "\"fast\" or \"reference\"");
  integer("camera", "reference_samples", [](Config& c) -> int& { return c.camera.reference_samples; }, {1, 64}, "reference path: n x n samples per pixel");
  text("camera", "photometry", [](Config& c) -> std::string& { return c.camera.photometry; }, "\"lommel-seeliger\", \"lambert\" or \"lunar-lambert\" (McEwen)");
  integer("nav", "map_levels", [](Config& c) -> int& { return c.nav.map_levels; }, {1, 12}, "reference-map pyramid levels (2^l posts per pixel)");
  real("nav", "search_sigmas", [](Config& c) -> double& { return c.nav.search_sigmas; }, {0.5, 10}, "TRN search half-width in sigmas of the predicted position");
  integer("nav", "max_search_px", [](Config& c) -> int& { return c.nav.max_search_px; }, {2, 256}, "TRN search half-width limit [map pixels]; wider moves to a coarser level");
  integer("nav", "max_template_px", [](Config& c) -> int& { return c.nav.max_template_px; }, {8, 1024}, "TRN: the finest map level whose template (the frame on map pixels) has at most this many pixels a side");
  real("nav", "min_peak", [](Config& c) -> double& { return c.nav.min_peak; }, {0, 1}, "TRN: NCC peak below this gives no fix");
  real("nav", "min_contrast", [](Config& c) -> double& { return c.nav.min_contrast; }, {0, 1}, "TRN: map window standard deviation below this gives no fix");
  real("nav", "fix_sigma_floor_px", [](Config& c) -> double& { return c.nav.fix_sigma_floor_px; }, {0, 100}, "TRN fix 1-sigma floor [map pixels]");
  real("nav", "fix_sigma_scale", [](Config& c) -> double& { return c.nav.fix_sigma_scale; }, {1e-3, 1e3}, "TRN fix sigma multiplier");
  real("nav", "accel_sigma_mps2", [](Config& c) -> double& { return c.nav.accel_sigma_mps2; }, {1e-6, 100}, "navigation filter white acceleration noise [m/s^2]");
  real("nav", "alt_sigma_m", [](Config& c) -> double& { return c.nav.alt_sigma_m; }, {1e-3, 1e4}, "altimeter altitude 1-sigma assumed by the filter [m]");
  real("nav", "vz_sigma_mps", [](Config& c) -> double& { return c.nav.vz_sigma_mps; }, {1e-4, 100}, "altimeter vertical-speed 1-sigma assumed by the filter [m/s]");
  real("nav", "gate_chi2", [](Config& c) -> double& { return c.nav.gate_chi2; }, {0, 1e6}, "TRN fix gate on the squared Mahalanobis distance");
  real("nav", "terminal_descent_m", [](Config& c) -> double& { return c.nav.terminal_descent_m; }, {0, 1e3}, "trn-zemzev: below this estimated z hold the target velocity to the crossing [m]");
  real("nav", "terminal_xy_m", [](Config& c) -> double& { return c.nav.terminal_xy_m; }, {0, 1e3}, "trn guidance: below this estimated z only null the horizontal velocity, no longer chase the position [m]");
  real("nav", "map_sun_elevation_deg", [](Config& c) -> double& { return c.nav.map_sun_elevation_deg; }, {0, 90}, "TRN reference map shaded for this sun elevation [deg]; 0 = the flight's (camera.sun_*)");
  real("nav", "map_sun_azimuth_deg", [](Config& c) -> double& { return c.nav.map_sun_azimuth_deg; }, {-360, 360}, "TRN reference map sun azimuth [deg] (with map_sun_elevation_deg > 0)");
  real("envelope", "sun_elevation_below_deg", [](Config& c) -> double& { return c.envelope.sun_elevation_below_deg; }, {0, 89}, "per episode: sun elevation down to nominal - this [deg]");
  real("envelope", "sun_elevation_above_deg", [](Config& c) -> double& { return c.envelope.sun_elevation_above_deg; }, {0, 89}, "per episode: sun elevation up to nominal + this [deg]");
  real("envelope", "sun_azimuth_spread_deg", [](Config& c) -> double& { return c.envelope.sun_azimuth_spread_deg; }, {0, 180}, "per episode: sun azimuth within nominal +/- this [deg]");
  integer("envelope", "sun_elevation_steps", [](Config& c) -> int& { return c.envelope.sun_elevation_steps; }, {1, 64}, "fast renderer: suns (radiance maps) across the elevation range");
  integer("envelope", "sun_azimuth_steps", [](Config& c) -> int& { return c.envelope.sun_azimuth_steps; }, {1, 64}, "fast renderer: suns (radiance maps) across the azimuth range");
  boolean("envelope", "sun_draw_nodes", [](Config& c) -> bool& { return c.envelope.sun_draw_nodes; }, "per episode: every sun of the grid equally likely (false: uniform in the range, then the nearest node: edges and corners drawn less)");
  real("envelope", "gain_spread", [](Config& c) -> double& { return c.envelope.gain_spread; }, {0, 0.9}, "per episode: camera gain uniform in 1 +/- this");
  real("envelope", "noise_sigma_max", [](Config& c) -> double& { return c.envelope.noise_sigma_max; }, {0, 0.5}, "per episode: extra pixel noise 1-sigma uniform in [0, this]");
  real("envelope", "boresight_sigma_deg", [](Config& c) -> double& { return c.envelope.boresight_sigma_deg; }, {0, 10}, "per episode: camera misalignment per axis, 1-sigma [deg]");
  real("envelope", "boresight_jitter_deg", [](Config& c) -> double& { return c.envelope.boresight_jitter_deg; }, {0, 10}, "camera pointing jitter (Gauss-Markov) per axis, 1-sigma [deg]");
  real("envelope", "boresight_jitter_tau_s", [](Config& c) -> double& { return c.envelope.boresight_jitter_tau_s; }, {0.01, 1e4}, "correlation time of the pointing jitter [s]");
  real("envelope", "altimeter_bias_frac_sigma", [](Config& c) -> double& { return c.envelope.altimeter_bias_frac_sigma; }, {0, 0.2}, "per episode: altimeter scale-factor error, 1-sigma");
  real("envelope", "altimeter_bias_m_sigma", [](Config& c) -> double& { return c.envelope.altimeter_bias_m_sigma; }, {0, 1e3}, "per episode: altimeter offset, 1-sigma [m]");
  // clang-format on
  return t;
}

const TomlTable<Config>& table() {
  static const TomlTable<Config> t = make_table();
  return t;
}

std::string fmt_real(double v) { return toml_real(v); }

void fail_field(const std::string& source, const std::string& field, const std::string& why) {
  throw InputError(source + ": field '" + field + "' " + why);
}

}  // namespace

bool is_foreign_config_section(const std::string& section) { return section == "train"; }

Config parse_config(const std::string& toml_text, const std::string& source) {
  Config c;
  table().parse(toml_text, source, c, is_foreign_config_section);
  validate_config(c, source);
  return c;
}

Config load_config(const std::string& path) {
  check_readable_file(path, "a configuration file");  // a folder would read as an empty file: the defaults
  return parse_config(read_file(path, "configuration file"), path);
}

Config with_config_value(const Config& base, const std::string& key, const std::string& value,
                         const std::string& source) {
  const size_t dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size() ||
      key.find_first_of(" =[]\n\"") != std::string::npos || value.find('\n') != std::string::npos) {
    throw InputError(source + ": '" + key + " = " + value +
                     "' is not SECTION.KEY = VALUE (e.g. camera.sun_elevation_deg = 20)");
  }
  Config c = base;
  const std::string text = "[" + key.substr(0, dot) + "]\n" + key.substr(dot + 1) + " = " + value + "\n";
  table().parse(text, source + " (" + key + " = " + value + ")", c, is_foreign_config_section);
  validate_config(c, source + " (" + key + " = " + value + ")");
  return c;
}

void validate_config(const Config& c, const std::string& source) {
  table().check_ranges(c, source);
  // Consistency between fields.
  if (c.vehicle.dry_mass_kg * 1.0 >= c.vehicle.wet_mass_kg * (1.0 - c.dispersion.mass_frac)) {
    fail_field(source, "vehicle.dry_mass_kg",
               "= " + fmt_real(c.vehicle.dry_mass_kg) + " leaves no propellant at the lowest dispersed wet mass " +
                   fmt_real(c.vehicle.wet_mass_kg * (1.0 - c.dispersion.mass_frac)) + " kg");
  }
  if (c.vehicle.tmin_n > c.vehicle.tmax_n) {
    fail_field(source, "vehicle.tmin_n",
               "= " + fmt_real(c.vehicle.tmin_n) + " exceeds vehicle.tmax_n = " + fmt_real(c.vehicle.tmax_n));
  }
  if (c.dispersion.failure_factor_min > c.dispersion.failure_factor_max) {
    fail_field(source, "dispersion.failure_factor_min",
               "= " + fmt_real(c.dispersion.failure_factor_min) +
                   " exceeds failure_factor_max = " + fmt_real(c.dispersion.failure_factor_max));
  }
  for (int i = 0; i < 3; ++i) {
    if (c.initial.r_min_m[i] > c.initial.r_max_m[i])
      fail_field(source, "initial.r_min_m", "exceeds initial.r_max_m on axis " + std::to_string(i));
    if (c.initial.v_min_mps[i] > c.initial.v_max_mps[i])
      fail_field(source, "initial.v_min_mps", "exceeds initial.v_max_mps on axis " + std::to_string(i));
  }
  if (c.terrain.source != "procedural" && c.terrain.source != "dtm") {
    fail_field(source, "terrain.source", "= \"" + c.terrain.source + "\" is not one of \"procedural\", \"dtm\"");
  }
  if (c.terrain.source == "dtm" && c.terrain.dtm_path.empty())
    fail_field(source, "terrain.dtm_path", "is empty but terrain.source = \"dtm\"");
  if (c.camera.renderer != "fast" && c.camera.renderer != "reference") {
    fail_field(source, "camera.renderer", "= \"" + c.camera.renderer + "\" is not one of \"fast\", \"reference\"");
  }
  if (c.camera.photometry != "lommel-seeliger" && c.camera.photometry != "lambert" &&
      c.camera.photometry != "lunar-lambert") {
    fail_field(source, "camera.photometry",
               "= \"" + c.camera.photometry + "\" is not one of \"lommel-seeliger\", \"lambert\", \"lunar-lambert\"");
  }
  const double el = c.camera.sun_elevation_deg;
  if (el - c.envelope.sun_elevation_below_deg < 0.5 || el + c.envelope.sun_elevation_above_deg > 90.0) {
    fail_field(source, "envelope.sun_elevation_below_deg",
               "/ sun_elevation_above_deg take the sun to [" + fmt_real(el - c.envelope.sun_elevation_below_deg) +
                   ", " + fmt_real(el + c.envelope.sun_elevation_above_deg) +
                   "] deg, outside [0.5, 90] around camera.sun_elevation_deg = " + fmt_real(el));
  }
  // A field of view beyond 90 degrees is no navigation camera, and the terrain sized to
  // its footprint grows without bound (a 1 mm lens: 174 degrees, minutes of terrain).
  if (c.camera.sensor_mm / c.camera.focal_mm > 2.0) {
    fail_field(source, "camera.focal_mm",
               "= " + fmt_real(c.camera.focal_mm) + " with camera.sensor_mm = " + fmt_real(c.camera.sensor_mm) +
                   " gives a field of view above 90 deg (sensor / focal must be <= 2)");
  }
  if (c.initial.r_min_m.z() <= 0.0) {
    fail_field(source, "initial.r_min_m",
               "z = " + fmt_real(c.initial.r_min_m.z()) + " must be above the target (z > 0)");
  }
}

std::string to_toml(const Config& config) {
  return "# pinpoint configuration (complete; every key shown with the value used)\n" +
         table().write(config, true, TomlQuotes::kToml);
}

}  // namespace pinpoint

#include "sim/camera/camera_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "sim/camera/photometry.hpp"

namespace pinpoint {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}  // namespace

int SunGrid::nearest(double elevation_deg, double azimuth_deg) const {
  auto index = [](double v, double lo, double hi, int steps) {
    if (steps <= 1 || hi <= lo) return 0;
    return std::clamp(static_cast<int>(std::lround((v - lo) / (hi - lo) * (steps - 1))), 0, steps - 1);
  };
  return index(elevation_deg, el_lo, el_hi, el_steps) * az_steps + index(azimuth_deg, az_lo, az_hi, az_steps);
}

int SunGrid::node_of(double u_el, double u_az) const {
  auto index = [](double u, int steps) { return std::clamp(static_cast<int>(std::floor(u * steps)), 0, steps - 1); };
  return index(u_el, el_steps) * az_steps + index(u_az, az_steps);
}

SunGrid sun_grid(const CameraParams& c, const EnvelopeParams& e) {
  SunGrid g;
  g.el_lo = c.sun_elevation_deg - e.sun_elevation_below_deg;
  g.el_hi = c.sun_elevation_deg + e.sun_elevation_above_deg;
  g.az_lo = c.sun_azimuth_deg - e.sun_azimuth_spread_deg;
  g.az_hi = c.sun_azimuth_deg + e.sun_azimuth_spread_deg;
  g.el_steps = g.el_hi > g.el_lo ? e.sun_elevation_steps : 1;
  g.az_steps = g.az_hi > g.az_lo ? e.sun_azimuth_steps : 1;
  return g;
}

CameraSensor::CameraSensor(std::shared_ptr<const Renderer> renderer, const CameraParams& params)
    : CameraSensor(std::vector<SunNode>{SunNode{params.sun_elevation_deg, params.sun_azimuth_deg, std::move(renderer)}},
                   params, EnvelopeParams{}) {}

CameraSensor::CameraSensor(std::vector<SunNode> suns, const CameraParams& params, const EnvelopeParams& envelope)
    : suns_(std::move(suns)),
      grid_(sun_grid(params, envelope)),
      cam_(PinholeCamera::from(params)),
      params_(params),
      env_(envelope) {
  if (static_cast<int>(suns_.size()) != grid_.size()) {
    throw InputError("camera: " + std::to_string(suns_.size()) + " sun renderers for a sun grid of " +
                     std::to_string(grid_.size()));
  }
  cond_ = CameraConditions{params.sun_elevation_deg, params.sun_azimuth_deg, 1.0, params.noise_sigma, 0.0, 0.0};
  renderer_ = suns_.front().renderer.get();
}

void CameraSensor::reset(Rng& rng) {
  first_frame_ = true;
  jitter_x_rad_ = jitter_y_rad_ = 0.0;
  cond_ = CameraConditions{params_.sun_elevation_deg, params_.sun_azimuth_deg, 1.0, params_.noise_sigma, 0.0, 0.0};
  renderer_ = suns_.front().renderer.get();
  if (!env_.camera_varies()) return;  // nominal conditions: nothing drawn
  // Always the same draws in the same order.
  const double u_el = rng.uniform(), u_az = rng.uniform(), u_gain = rng.uniform(), u_noise = rng.uniform();
  const double n_bx = rng.normal(), n_by = rng.normal(), n_jx = rng.normal(), n_jy = rng.normal();
  const double el = grid_.el_lo + (grid_.el_hi - grid_.el_lo) * u_el;
  const double az = grid_.az_lo + (grid_.az_hi - grid_.az_lo) * u_az;
  const int k = env_.sun_draw_nodes ? grid_.node_of(u_el, u_az) : grid_.nearest(el, az);
  const SunNode& node = suns_[static_cast<size_t>(k)];
  renderer_ = node.renderer.get();
  cond_.sun_elevation_deg = node.elevation_deg;
  cond_.sun_azimuth_deg = node.azimuth_deg;
  cond_.gain = 1.0 + env_.gain_spread * (2.0 * u_gain - 1.0);
  cond_.noise_sigma = params_.noise_sigma + env_.noise_sigma_max * u_noise;
  cond_.boresight_x_deg = env_.boresight_sigma_deg * n_bx;
  cond_.boresight_y_deg = env_.boresight_sigma_deg * n_by;
  jitter_x_rad_ = env_.boresight_jitter_deg * kDegToRad * n_jx;  // the stationary distribution
  jitter_y_rad_ = env_.boresight_jitter_deg * kDegToRad * n_jy;
}

void CameraSensor::measure(const SensorContext& ctx, Rng& rng, Observation& obs) {
  CameraFrame& frame = obs.camera;
  const size_t n = static_cast<size_t>(cam_.size) * static_cast<size_t>(cam_.size);
  frame.size = cam_.size;
  frame.pixels.resize(n);
  frame.t_s = ctx.t_s;
  frame.sun_dir = sun_direction(cond_.sun_elevation_deg, cond_.sun_azimuth_deg);
  if (env_.boresight_jitter_deg > 0.0 && !first_frame_) {
    const double phi = std::exp(-(ctx.t_s - last_t_s_) / env_.boresight_jitter_tau_s);
    const double q = env_.boresight_jitter_deg * kDegToRad * std::sqrt(std::max(0.0, 1.0 - phi * phi));
    jitter_x_rad_ = phi * jitter_x_rad_ + q * rng.normal();
    jitter_y_rad_ = phi * jitter_y_rad_ + q * rng.normal();
  }
  first_frame_ = false;
  last_t_s_ = ctx.t_s;
  Vec3 r = ctx.state.r_m;
  if (env_.boresight_sigma_deg > 0.0 || env_.boresight_jitter_deg > 0.0) {
    const double h = std::max(0.0, r.z() - ctx.surface.ground_z_m(r.x(), r.y()));
    r.x() += h * std::tan(cond_.boresight_x_deg * kDegToRad + jitter_x_rad_);
    r.y() += h * std::tan(cond_.boresight_y_deg * kDegToRad + jitter_y_rad_);
  }
  renderer_->render(r, cam_, scratch_, frame.pixels.data());
  if (cond_.gain != 1.0) {
    for (float& p : frame.pixels) p = static_cast<float>(std::clamp(p * cond_.gain, 0.0, 1.0));
  }
  if (cond_.noise_sigma > 0.0) {
    for (float& p : frame.pixels) p = static_cast<float>(std::clamp(p + cond_.noise_sigma * rng.normal(), 0.0, 1.0));
  }
}

}  // namespace pinpoint

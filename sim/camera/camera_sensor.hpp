// The down-looking camera as a Sensor: renders obs.camera from the lander position with
// the shared (thread-safe) renderer, optional white pixel noise from the episode's Rng
// (drawn only when the noise sigma > 0, one normal per pixel). The pixel buffer and the
// render scratch are reused: no allocation per frame after the first.
//
// Operating envelope (EnvelopeParams, drawn in reset() only when the envelope varies a
// camera condition, always all of them in one order so the stream does not depend on
// which): the episode's sun (the nearest node of the world's sun grid, each node its own
// renderer), a gain on the exposure, extra pixel noise, and a boresight misalignment
// (constant, plus a first-order Gauss-Markov jitter stepped per frame). The 3-DOF lander
// keeps the camera nadir; a pointing error of a few tenths of a degree is rendered as
// the footprint shift it causes, the camera moved by h tan(theta) over the ground below
// (the change of perspective it also causes is second order in theta and left out).
#pragma once
#include <memory>
#include <vector>

#include "sim/camera/renderer.hpp"
#include "sim/sensor.hpp"

namespace pinpoint {

// One sun of the world's grid and the renderer that shades the terrain under it.
struct SunNode {
  double elevation_deg = 0.0;
  double azimuth_deg = 0.0;
  std::shared_ptr<const Renderer> renderer;
};

// The sun grid of an envelope around the nominal camera (one node when the sun is
// fixed): elevation-major, sun_elevation_steps x sun_azimuth_steps nodes.
struct SunGrid {
  double el_lo = 0.0, el_hi = 0.0, az_lo = 0.0, az_hi = 0.0;
  int el_steps = 1, az_steps = 1;
  double elevation(int i) const {
    return el_steps > 1 ? el_lo + (el_hi - el_lo) * i / (el_steps - 1) : 0.5 * (el_lo + el_hi);
  }
  double azimuth(int j) const {
    return az_steps > 1 ? az_lo + (az_hi - az_lo) * j / (az_steps - 1) : 0.5 * (az_lo + az_hi);
  }
  // Index of the node nearest (elevation, azimuth) in grid units.
  int nearest(double elevation_deg, double azimuth_deg) const;
  // Index of the node that uniform draws u_el, u_az in [0, 1) pick when every node is
  // equally likely (EnvelopeParams::sun_draw_nodes).
  int node_of(double u_el, double u_az) const;
  int size() const { return el_steps * az_steps; }
};
SunGrid sun_grid(const CameraParams& camera, const EnvelopeParams& envelope);

// The conditions one episode's camera flies in (for tests and reports).
struct CameraConditions {
  double sun_elevation_deg = 0.0;
  double sun_azimuth_deg = 0.0;
  double gain = 1.0;
  double noise_sigma = 0.0;
  double boresight_x_deg = 0.0;  // constant part
  double boresight_y_deg = 0.0;
};

class CameraSensor final : public Sensor {
 public:
  CameraSensor(std::shared_ptr<const Renderer> renderer, const CameraParams& params);
  // suns: the world's sun grid (sun_grid(params, envelope).size() nodes, same order).
  CameraSensor(std::vector<SunNode> suns, const CameraParams& params, const EnvelopeParams& envelope);
  void reset(Rng& rng) override;
  void measure(const SensorContext& ctx, Rng& rng, Observation& obs) override;
  const CameraConditions& conditions() const { return cond_; }

 private:
  std::vector<SunNode> suns_;
  SunGrid grid_;
  PinholeCamera cam_;
  CameraParams params_;
  EnvelopeParams env_;
  CameraConditions cond_;
  const Renderer* renderer_ = nullptr;  // the episode's sun
  double jitter_x_rad_ = 0.0, jitter_y_rad_ = 0.0;
  double last_t_s_ = 0.0;
  bool first_frame_ = true;
  RenderScratch scratch_;
};

}  // namespace pinpoint

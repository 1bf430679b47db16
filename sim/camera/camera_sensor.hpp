// The down-looking camera as a Sensor: renders obs.camera from the lander position with
// the shared (thread-safe) renderer, optional white pixel noise from the episode's Rng
// (drawn only when noise_sigma > 0, one normal per pixel). The pixel buffer and the
// render scratch are reused: no allocation per frame after the first.
#pragma once
#include <memory>

#include "sim/camera/renderer.hpp"
#include "sim/sensor.hpp"

namespace pinpoint {

class CameraSensor final : public Sensor {
 public:
  CameraSensor(std::shared_ptr<const Renderer> renderer, const CameraParams& params)
      : renderer_(std::move(renderer)), cam_(PinholeCamera::from(params)), noise_sigma_(params.noise_sigma) {}
  void measure(const SensorContext& ctx, Rng& rng, Observation& obs) override;

 private:
  std::shared_ptr<const Renderer> renderer_;
  PinholeCamera cam_;
  double noise_sigma_;
  RenderScratch scratch_;
};

}  // namespace pinpoint

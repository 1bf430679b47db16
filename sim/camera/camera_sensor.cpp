#include "sim/camera/camera_sensor.hpp"

#include <algorithm>

namespace pinpoint {

void CameraSensor::measure(const SensorContext& ctx, Rng& rng, Observation& obs) {
  CameraFrame& frame = obs.camera;
  const size_t n = static_cast<size_t>(cam_.size) * static_cast<size_t>(cam_.size);
  frame.size = cam_.size;
  frame.pixels.resize(n);
  frame.t_s = ctx.t_s;
  renderer_->render(ctx.state.r_m, cam_, scratch_, frame.pixels.data());
  if (noise_sigma_ > 0.0) {
    for (float& p : frame.pixels) p = static_cast<float>(std::clamp(p + noise_sigma_ * rng.normal(), 0.0, 1.0));
  }
}

}  // namespace pinpoint

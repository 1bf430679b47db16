// sim/frame_recorder.hpp - a Guidance decorator that keeps a copy of every camera frame
// its inner guidance law is shown (one per guidance step, in order), so tools can save an
// episode's frames exactly as the environment delivered them. Beside the interface it
// wraps (not in camera/: it records whatever the sensors deliver).
#pragma once
#include <memory>
#include <vector>

#include "sim/guidance.hpp"

namespace pinpoint {

class FrameRecorder final : public Guidance {
 public:
  explicit FrameRecorder(std::unique_ptr<Guidance> inner) : inner_(std::move(inner)) {}
  void reset(const Scenario& scenario) override {
    frames_.clear();
    inner_->reset(scenario);
  }
  Vec3 command_n(const Observation& obs) override {
    if (obs.camera.size > 0) frames_.push_back(obs.camera);
    return inner_->command_n(obs);
  }
  const std::vector<CameraFrame>& frames() const { return frames_; }

 private:
  std::unique_ptr<Guidance> inner_;
  std::vector<CameraFrame> frames_;
};

}  // namespace pinpoint

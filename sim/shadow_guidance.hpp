// sim/shadow_guidance.hpp - a Guidance decorator that flies its inner law and asks a
// second law (the shadow) what it would command at every step, without flying it. Why:
// DAgger labels a student's own states with its teacher's commands; a shadow teacher
// behind a flown student shows where along the descent the two part (`pinpoint eval
// --shadow`), which the terminal errors alone cannot. The shadow sees every observation
// the inner law sees, in order, so a law with memory (the probing teacher's cap test)
// runs on the student's motion as it does in training.
#pragma once
#include <memory>
#include <vector>

#include "sim/guidance.hpp"

namespace pinpoint {

struct ShadowCommand {
  double t_s = 0.0;
  Vec3 command_n = Vec3::Zero();  // the shadow's command at this step [N, target frame]
};

class ShadowGuidance final : public Guidance {
 public:
  ShadowGuidance(std::unique_ptr<Guidance> inner, std::unique_ptr<Guidance> shadow)
      : inner_(std::move(inner)), shadow_(std::move(shadow)) {}
  void reset(const Scenario& scenario) override {
    commands_.clear();
    inner_->reset(scenario);
    shadow_->reset(scenario);
  }
  Vec3 command_n(const Observation& obs) override {
    commands_.push_back(ShadowCommand{obs.t_s, shadow_->command_n(obs)});
    return inner_->command_n(obs);
  }
  // One per guidance step of the episode since the last reset, in order.
  const std::vector<ShadowCommand>& commands() const { return commands_; }

 private:
  std::unique_ptr<Guidance> inner_, shadow_;
  std::vector<ShadowCommand> commands_;
};

}  // namespace pinpoint

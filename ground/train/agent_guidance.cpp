#include "ground/train/agent_guidance.hpp"

#include "bridge/flight_config.hpp"
#include "ground/train/policy_inputs.hpp"
#include "pinpoint/flight/shapes.hpp"

namespace pinpoint::train {

AgentGuidance::AgentGuidance(const Agent& agent, const Config& config)
    : mode_(agent.mode()),
      fz_(agent.frozen()),
      tmax_n_(static_cast<float>(config.vehicle.tmax_n)),
      model_(accel_model(config)),
      memory_(model_) {
  if (mode_ == Mode::kImage) {
    image_policy_ = agent.image_policy;
  } else {
    state_policy_ = agent.state_policy;
  }
  in_u_.resize(mode_ == Mode::kImage ? kImagePixels : kStateInputs, 1);
  vec_u_.setZero(pinpoint::flight::kVectorInputs, 1);
  h_.setZero(pinpoint::flight::kGruHidden, 1);
  keep_.setOnes(1, 1);
}

void AgentGuidance::reset(const Scenario&) {
  h_.setZero(pinpoint::flight::kGruHidden, 1);
  vec_u_.setZero(pinpoint::flight::kVectorInputs, 1);
  memory_ = ContextMemory(model_);
}

Vec3 AgentGuidance::command_n(const Observation& obs) {
  raw_policy_inputs(obs, mode_, fi_, st_);
  normalise_policy_inputs(mode_, fz_, fi_, st_, memory_.context(fi_), in_u_.data(), vec_u_.data());
  const nn::Mat<float>& mean = mode_ == Mode::kImage ? image_policy_.forward(in_u_, vec_u_, h_, keep_, 1, 1)
                                                     : state_policy_.forward(in_u_, vec_u_, h_, keep_, 1, 1);
  for (int i = 0; i < 3; ++i) action_[i] = mean(i, 0);
  h_ = mode_ == Mode::kImage ? image_policy_.hidden() : state_policy_.hidden();
  const Vec3 thrust = action_thrust_n(action_, tmax_n_);
  memory_.remember(thrust);
  return thrust;
}

GuidanceFactory agent_guidance_factory(std::shared_ptr<const Agent> agent, const Config& config) {
  return [agent, config]() { return std::make_unique<AgentGuidance>(*agent, config); };
}

}  // namespace pinpoint::train

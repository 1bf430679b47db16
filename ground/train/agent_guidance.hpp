// ground/train/agent_guidance.hpp - a trained policy flown in-process with the trainer's own
// float forward pass, behind the simulator's Guidance interface (sim/guidance.hpp): the
// deterministic policy of the rollouts (the mean action, no sampling). This is how
// `pinpoint eval --weights` flies a state-mode checkpoint, whose policy is not the flight
// network; it serves image mode too (the trainer's side of the flight executive).
//
// Each instance owns a copy of the network (one instance per thread: a GuidanceFactory is
// called per worker), the agent's frozen input statistics and Tmax. reset() zeroes the GRU
// hidden state; command_n() builds and normalises the inputs, steps the network and maps
// the action to thrust with the collector's code (policy_inputs.hpp), so flying it through
// fly_episode reproduces the collector's deterministic episode bit for bit.
#pragma once

#include <memory>

#include "ground/nn/policy_net.hpp"
#include "ground/train/agent.hpp"
#include "ground/train/obs_adapter.hpp"
#include "ground/train/policy_inputs.hpp"
#include "ground/train/state_policy.hpp"
#include "sim/config.hpp"
#include "sim/guidance.hpp"

namespace pinpoint::train {

class AgentGuidance final : public Guidance {
 public:
  // Copies the policy of the agent's mode and its frozen normalisation; actions map to
  // thrust with config.vehicle.tmax_n (as in the collector).
  AgentGuidance(const Agent& agent, const Config& config);
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  Mode mode() const { return mode_; }
  // The mean action of the last command_n() call.
  const float* last_action() const { return action_; }

 private:
  Mode mode_;
  FrozenNormalisation fz_;
  float tmax_n_;
  nn::PolicyNet<float> image_policy_;   // image mode
  StatePolicyNet<float> state_policy_;  // state mode
  nn::Mat<float> in_u_, vec_u_, h_, keep_;
  pinpoint::flight::AccelModel model_;
  ContextMemory memory_;
  FlightInputs fi_{};
  float st_[kStateInputs] = {};
  float action_[3] = {0.0f, 0.0f, 0.0f};
};

// Instances flying a shared (read-only) agent, one per call.
GuidanceFactory agent_guidance_factory(std::shared_ptr<const Agent> agent, const Config& config);

}  // namespace pinpoint::train

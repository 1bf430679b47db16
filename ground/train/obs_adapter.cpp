#include "ground/train/obs_adapter.hpp"

#include <algorithm>
#include <cmath>

#include "sim/reward.hpp"

namespace pinpoint::train {

void state_inputs(const Observation& obs, float out[kStateInputs]) {
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<float>(obs.truth.r_m[i]);
    out[3 + i] = static_cast<float>(obs.truth.v_mps[i]);
  }
  out[6] = static_cast<float>(obs.truth.m_kg);
  const auto symlog = [](double x) { return std::copysign(std::log1p(std::abs(x)), x); };
  for (int i = 0; i < 3; ++i) {
    out[7 + i] = static_cast<float>(symlog(obs.truth.r_m[i]));
    out[10 + i] = static_cast<float>(symlog(obs.truth.v_mps[i]));
  }
}

void critic_inputs(const Observation& obs, const RewardParams& reward, float out[kCriticInputs]) {
  const VelocityTarget vt = velocity_target(obs.truth.r_m, obs.truth.v_mps, reward);
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(obs.truth.v_mps[i] - vt.v_targ_mps[i]);
  const double tgo = std::isfinite(vt.tgo_s) ? std::min(vt.tgo_s, kTgoCapS) : kTgoCapS;
  out[3] = static_cast<float>(tgo);
  out[4] = static_cast<float>(obs.truth.r_m.z());
}

void privileged_inputs(const Observation& obs, const Scenario& sc, float out[kPrivilegedInputs]) {
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<float>(obs.truth.r_m[i]);
    out[3 + i] = static_cast<float>(obs.truth.v_mps[i]);
    out[9 + i] = sc.failure_axis == i ? 1.0f : 0.0f;
  }
  out[6] = static_cast<float>(obs.truth.m_kg);
  out[7] = static_cast<float>(sc.g_scale);
  out[8] = static_cast<float>(sc.m0_scale);
  out[12] = static_cast<float>(sc.failure_axis >= 0 ? sc.failure_factor : 1.0);
  out[13] = static_cast<float>(obs.t_s);
}

}  // namespace pinpoint::train

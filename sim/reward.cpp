#include "sim/reward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pinpoint {

VelocityTarget velocity_target(const Vec3& r_m, const Vec3& v_mps, const RewardParams& p) {
  Vec3 r_hat, v_hat;
  double tau;
  if (r_m.z() > p.switch_altitude_m) {
    r_hat = r_m - Vec3(0.0, 0.0, p.switch_altitude_m);
    v_hat = v_mps - Vec3(0.0, 0.0, -2.0);
    tau = p.tau1_s;
  } else {
    r_hat = Vec3(0.0, 0.0, r_m.z());
    v_hat = v_mps - Vec3(0.0, 0.0, -1.0);
    tau = p.tau2_s;
  }
  const double rn = r_hat.norm();
  const double vn = v_hat.norm();
  VelocityTarget out;
  // At r_hat = 0 the direction is undefined and the field is zero; at v_hat = 0 tgo is
  // unbounded and the field saturates at its full magnitude.
  out.tgo_s = vn > 0.0 ? rn / vn : std::numeric_limits<double>::infinity();
  if (rn > 0.0) {
    out.v_targ_mps = -p.v0_mps * (r_hat / rn) * (1.0 - std::exp(-out.tgo_s / tau));
  } else {
    out.v_targ_mps = Vec3::Zero();
  }
  return out;
}

bool landing_success(const Vec3& r_m, const Vec3& v_mps, bool crossed, const EpisodeParams& e) {
  return crossed && r_m.norm() < e.r_lim_m && v_mps.norm() < e.v_lim_mps;
}

double terminal_shaping(const Vec3& r_m, const Vec3& v_mps, const Vec3& v_target_mps, const RewardParams& p) {
  const double er = std::min(r_m.norm(), p.terminal_pos_cap_m);
  const double ev = std::min((v_mps - v_target_mps).norm(), p.terminal_vel_cap_mps);
  return -(p.terminal_pos_weight * er + p.terminal_vel_weight * ev);
}

RewardTerms step_reward(const Vec3& r_m, const Vec3& v_mps, const Vec3& thrust_n, double tmax_n, bool landed,
                        const RewardParams& p) {
  const VelocityTarget vt = velocity_target(r_m, v_mps, p);
  RewardTerms t;
  t.velocity = p.alpha * (v_mps - vt.v_targ_mps).norm();
  t.thrust = p.beta * thrust_n.norm() / tmax_n;
  t.constant = p.eta;
  t.terminal = landed ? p.kappa : 0.0;
  return t;
}

}  // namespace pinpoint

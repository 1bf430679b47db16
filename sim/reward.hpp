// The shaped reward of spec §7 and the velocity field it tracks.
//   r = alpha ||v - v_targ|| + beta ||T||/Tmax + eta + kappa [landed]
//   v_targ = -v0 (r_hat/||r_hat||) (1 - exp(-tgo/tau)),  tgo = ||r_hat|| / ||v_hat||
// with r_hat = r - (0,0,5), v_hat = v - (0,0,-2), tau = tau1 while z > 5 m, and
// r_hat = (0,0,z), v_hat = v - (0,0,-1), tau = tau2 below. The thrust term is normalised
// by Tmax so that beta weighs a number in [0, 1].
#pragma once
#include "sim/config.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

struct VelocityTarget {
  Vec3 v_targ_mps;
  double tgo_s;
};
VelocityTarget velocity_target(const Vec3& r_m, const Vec3& v_mps, const RewardParams& p);

// "Landed" of the terminal bonus: z < 0 (crossed), ||r|| < r_lim and ||v|| < v_lim.
bool landing_success(const Vec3& r_m, const Vec3& v_mps, bool crossed, const EpisodeParams& e);

struct RewardTerms {
  double velocity;  // alpha ||v - v_targ||
  double thrust;    // beta ||T|| / Tmax
  double constant;  // eta
  double terminal;  // kappa if landed, plus the optional terminal shaping at an end
  double total() const { return velocity + thrust + constant + terminal; }
};

// The optional terminal shaping of RewardParams (<= 0), for a state where the episode ends.
double terminal_shaping(const Vec3& r_m, const Vec3& v_mps, const Vec3& v_target_mps, const RewardParams& p);
RewardTerms step_reward(const Vec3& r_m, const Vec3& v_mps, const Vec3& thrust_n, double tmax_n, bool landed,
                        const RewardParams& p);

}  // namespace pinpoint

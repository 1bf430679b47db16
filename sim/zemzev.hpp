// ZEM/ZEV feedback guidance (the classical, energy-optimal baseline), flown with the
// true state and the episode's true gravity and mass:
//   ZEM = r_f - (r + v t_go + g t_go^2 / 2),   ZEV = v_f - (v + g t_go)
//   a   = 6 ZEM / t_go^2 - 2 ZEV / t_go        (includes the gravity compensation -g)
//   T   = m a
// Time to go is re-chosen at every step as the smallest positive root of the quartic
// of the free-final-time optimality condition (H(t_f) = 0, equivalently dJ/dt_go = 0 of
// the energy cost J = 1/2 integral |a|^2 dt):
//   |g|^2 t^4 - 4 (v.v + v.v_f + v_f.v_f) t^2 + 24 (r_f - r).(v + v_f) t - 36 |r_f - r|^2 = 0
// and never below tgo_min_s (guards the division). Close to the target on the target
// velocity the smallest root tends to z / |v_f,z|, the time to the crossing, so the
// command stays finite and the lander crosses z = 0 at the target speed.
#pragma once
#include "sim/config.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

struct ZemZevParams {
  Vec3 r_f_m = Vec3::Zero();
  Vec3 v_f_mps{0.0, 0.0, -1.0};
  double tgo_min_s = 0.05;
};

// The smallest positive root of the t_go quartic (a bracket by scanning, then bisection).
double zemzev_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, const ZemZevParams& p);
// Commanded acceleration for a given t_go.
Vec3 zemzev_acceleration(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo_s, const ZemZevParams& p);

class ZemZevGuidance final : public Guidance {
 public:
  explicit ZemZevGuidance(const ZemZevParams& p) : p_(p) {}
  void reset(const Scenario&) override {}
  Vec3 command_n(const Observation& obs) override;
  double last_tgo_s() const { return last_tgo_s_; }

 private:
  ZemZevParams p_;
  double last_tgo_s_ = 0.0;
};

ZemZevParams zemzev_params(const Config& config);

}  // namespace pinpoint

// Failure-adaptive guidance on the true state (`--guidance adaptive`): the strong classical
// baseline, and a teacher. It is not told of the engine failure; it finds it out.
//
// Identification: every step it compares the thrust it commanded with the thrust the
// motion shows, m (dv/dt - g) over the last step (the true state and gravity, as the
// ZEM/ZEV baseline has them). An axis that delivered less than commanded is failed, its
// cap the delivered magnitude; an axis that delivered a command above the highest factor
// the dispersions allow (failure_factor_max) is healthy. The first steps probe for it:
// step 0 commands the vertical axis to probe_factor x Tmax, step 1 the downrange axis (the
// two that carry the braking, both wanted early anyway); the crossrange axis is never
// probed and is planned within failure_factor_min x Tmax (what any failure leaves) until
// it is seen healthy: the hedge costs nothing measurable, as the descent needs little
// crossrange thrust.
// Planning: the fuel-optimal problem (fuel_optimal.hpp) from the current state within the
// identified caps, free final time at the first plan and whenever a failure is found,
// else re-solved every replan_period_s for the remaining time (a receding horizon).
// Between plans it tracks the plan: the planned acceleration plus a critically damped
// correction towards the planned state (the plan's own zero-order-hold solution at that
// time), times the current mass. When the target cannot be reached it flies the closest
// descent (the planner's terminal state is elastic); without any plan, ZEM/ZEV.
//
// Informed (`informed`, `--guidance adaptive-informed`, the trainer's teacher
// "adaptive-informed"): the same planner told the failure by the scenario at reset, with
// no probes and no identification. Not a flight law (no flight computer knows its failure
// beforehand): the privileged teacher of the image policy, whose labels stay right when
// the student flies (identification compares the teacher's own command with the motion,
// which the student's command made), and an upper bound on what identification can buy.
#pragma once
#include <array>

#include "sim/config.hpp"
#include "sim/guidance.hpp"
#include "sim/optimal/fuel_optimal.hpp"
#include "sim/zemzev.hpp"

namespace pinpoint {

struct AdaptiveParams {
  DescentProblem vehicle;  // tmax, tmin, exhaust velocity, dry mass, target, glide, max time
  double failure_factor_min = 0.5;
  double failure_factor_max = 0.9;
  double probe_factor = 0.95;        // probe command on an axis, x Tmax (> failure_factor_max)
  double identify_tol_frac = 0.005;  // commanded - delivered above this x Tmax: failed (an estimated state needs more)
  double plan_dt_s = 3.0;            // interval of the plan (about)
  double replan_period_s = 10.0;
  double min_replan_tgo_s = 8.0;     // below this the last plan is flown to its end
  double track_omega_rps = 0.5;      // bandwidth of the tracking correction (damping 1)
  double plan_thrust_margin = 0.95;  // the plan's thrust bounds, x the identified ones
  double landing_pos_m = 5.0;        // the success box (episode.r_lim_m, v_lim_mps): a plan
  double landing_vel_mps = 2.0;      //   missing by a hundredth of it is good enough to fly
  bool informed = false;             // told the failure at reset (a privileged teacher)
  OptimalOptions optimal;
  ZemZevParams fallback;
};
AdaptiveParams adaptive_params(const Config& config, bool informed = false);

class AdaptiveGuidance final : public Guidance {
 public:
  explicit AdaptiveGuidance(const AdaptiveParams& p) : p_(p) {}
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;

  enum class Axis { kUnknown, kHealthy, kFailed };
  Axis axis_state(int i) const { return axis_[static_cast<size_t>(i)]; }
  double axis_cap_n(int i) const { return cap_n_[static_cast<size_t>(i)]; }
  int plans() const { return plans_; }
  int fallbacks() const { return fallbacks_; }

 private:
  void identify(const Observation& obs);
  bool plan(const Observation& obs, bool free_time);
  bool close(const OptimalTrajectory& t) const;
  OptimalTrajectory solve(const Observation& obs, bool free_time, double margin) const;
  Vec3 limit(const Vec3& t) const;
  Vec3 track(const Observation& obs) const;

  AdaptiveParams p_;
  std::array<Axis, 3> axis_{};
  std::array<double, 3> cap_n_{};
  int step_ = 0;
  Vec3 last_cmd_n_ = Vec3::Zero();
  Vec3 last_v_ = Vec3::Zero();
  double last_t_ = 0.0, last_m_ = 0.0;
  bool replan_now_ = true;
  OptimalTrajectory plan_;
  double plan_t0_s_ = 0.0;  // time the plan starts
  double last_plan_try_s_ = -1e30;
  double plan_tf_s_ = 0.0;  // absolute final time of the plan
  int plans_ = 0, fallbacks_ = 0;
};

}  // namespace pinpoint

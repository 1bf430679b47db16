// "trn-zemzev": the classical image-based baseline. Every guidance step the navigation
// filter is propagated with the previous command, updated by the altimeter and by the
// TRN fix of the camera frame (searched over the filter's predicted window), and ZEM/ZEV
// flies the estimate (position, velocity, the filter's mass model, nominal gravity)
// instead of the true state. The true state is read only to report the navigation error.
//
// Once the estimated z is below nav.terminal_descent_m (0: the estimate has reached the
// target) the law holds the target velocity to the true crossing (an estimate biased low
// would otherwise make ZEM/ZEV turn back and hover above the ground).
//
// Below nav.terminal_xy_m of estimated z the horizontal command only nulls the horizontal
// velocity against the target's (time constant kTerminalXyTauS): in the last seconds a
// TRN fix that moves the estimate by a metre made ZEM/ZEV (gain 6 / t_go^2) turn that
// metre into touchdown velocity; a metre is within the landing box, the velocity is not.
//
// Initial knowledge: the centre of the initial-condition box with its uniform variance
// (what the dispersions alone say) and the nominal wet mass.
//
// "trn-adaptive": the failure-adaptive guidance (sim/optimal/adaptive_guidance.hpp) on the
// same navigation: it is handed the observation with the estimate (position, velocity,
// the filter's mass, nominal gravity) in place of the true state, and its failure
// identification is off: every axis stays planned within failure_factor_min x Tmax (what
// any failure leaves). Identification reads the velocity change over a step; the
// filter's corrections move its estimate by more than a failure does (with a tolerance
// of 3 % of Tmax instead of the true state's 0.5 %, 8 of 40 episodes landed; the others
// crashed as after false failures), and the unknown mass (+-5 %) alone changes the thrust
// inferred at the probe about as much as the smallest failure's 5 % deficit.
#pragma once
#include <functional>
#include <memory>

#include "nav/localiser.hpp"
#include "nav/nav_filter.hpp"
#include "sim/guidance.hpp"
#include "sim/optimal/adaptive_guidance.hpp"
#include "sim/zemzev.hpp"

namespace pinpoint::nav {

// One guidance step as the navigation saw it (for the error-against-altitude profile).
struct NavStep {
  double t_s = 0.0;
  double true_alt_m = 0.0;  // true height above the mean ground of the footprint
  Vec3 r_true_m = Vec3::Zero(), v_true_mps = Vec3::Zero();
  Vec3 r_est_m = Vec3::Zero(), v_est_mps = Vec3::Zero();
  Mat6 P = Mat6::Zero();
  Fix fix;                    // this step's TRN fix (valid or not)
  bool fix_accepted = false;  // passed the filter's gate
};

// The navigation of both laws: filter propagation with the previous command, altimeter
// and TRN updates, the step report and the navigation error.
class TrnNavigator {
 public:
  TrnNavigator(std::shared_ptr<const ReferenceMap> map, const Config& config);
  void reset();
  // Updates the estimate with this step's measurements; `last_cmd_n` was held since the
  // previous call.
  void update(const Observation& obs, const Vec3& last_cmd_n);
  const NavFilter& filter() const { return filter_; }
  NavigationError error() const { return last_error_; }
  std::function<void(const NavStep&)> on_step;

 private:
  std::shared_ptr<const ReferenceMap> map_;
  Config config_;
  Localiser localiser_;
  NavFilter filter_;
  double last_t_s_ = 0.0;
  bool started_ = false;
  NavigationError last_error_;
};

class TrnZemZevGuidance final : public Guidance, public NavigatingGuidance {
 public:
  TrnZemZevGuidance(std::shared_ptr<const ReferenceMap> map, const Config& config);
  TrnZemZevGuidance(const TrnZemZevGuidance&) = delete;  // on_step refers to nav_
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  NavigationError navigation_error() const override { return nav_.error(); }
  const NavFilter& filter() const { return nav_.filter(); }
  // Called after every step's update (not owned; may be empty).
  std::function<void(const NavStep&)>& on_step = nav_.on_step;

 private:
  TrnNavigator nav_;
  NavParams np_;
  ZemZevParams zz_;
  Vec3 last_cmd_n_ = Vec3::Zero();
};

class TrnAdaptiveGuidance final : public Guidance, public NavigatingGuidance {
 public:
  TrnAdaptiveGuidance(std::shared_ptr<const ReferenceMap> map, const Config& config);
  TrnAdaptiveGuidance(const TrnAdaptiveGuidance&) = delete;
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  NavigationError navigation_error() const override { return nav_.error(); }
  const NavFilter& filter() const { return nav_.filter(); }
  const AdaptiveGuidance& law() const { return law_; }
  std::function<void(const NavStep&)>& on_step = nav_.on_step;

 private:
  TrnNavigator nav_;
  AdaptiveGuidance law_;
  Vec3 last_cmd_n_ = Vec3::Zero();
};

// The observation with the filter's estimate in place of the true state.
Observation estimated_observation(const Observation& obs, const NavFilter& f);

constexpr double kTerminalXyTauS = 0.5;
Eigen::Vector2d terminal_xy_accel(const Vec3& v_est_mps, const Vec3& v_f_mps);

// The filter's prior from the initial-condition box and the nominal mass.
void initial_estimate(const Config& config, Vec6& x, Mat6& P);

}  // namespace pinpoint::nav

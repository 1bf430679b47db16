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
// Initial knowledge: the centre of the initial-condition box with its uniform variance
// (what the dispersions alone say) and the nominal wet mass.
#pragma once
#include <functional>
#include <memory>

#include "nav/localiser.hpp"
#include "nav/nav_filter.hpp"
#include "sim/guidance.hpp"
#include "sim/zemzev.hpp"

namespace pinpoint::nav {

// One guidance step as the navigation saw it (for the error-against-altitude profile).
struct NavStep {
  double t_s = 0.0;
  double true_alt_m = 0.0;   // true height above the mean ground of the footprint
  Vec3 r_true_m = Vec3::Zero(), v_true_mps = Vec3::Zero();
  Vec3 r_est_m = Vec3::Zero(), v_est_mps = Vec3::Zero();
  Mat6 P = Mat6::Zero();
  Fix fix;                   // this step's TRN fix (valid or not)
  bool fix_accepted = false; // passed the filter's gate
};

class TrnZemZevGuidance final : public Guidance {
 public:
  TrnZemZevGuidance(std::shared_ptr<const ReferenceMap> map, const Config& config);
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  NavigationError navigation_error() const override { return last_error_; }
  const NavFilter& filter() const { return filter_; }
  // Called after every step's update (not owned; may be empty).
  std::function<void(const NavStep&)> on_step;

 private:
  std::shared_ptr<const ReferenceMap> map_;
  Config config_;
  Localiser localiser_;
  NavFilter filter_;
  ZemZevParams zz_;
  Vec3 last_cmd_n_ = Vec3::Zero();
  double last_t_s_ = 0.0;
  bool started_ = false;
  NavigationError last_error_;
};

// The filter's prior from the initial-condition box and the nominal mass.
void initial_estimate(const Config& config, Vec6& x, Mat6& P);

}  // namespace pinpoint::nav

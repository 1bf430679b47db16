#include "nav/trn_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pinpoint::nav {

void initial_estimate(const Config& c, Vec6& x, Mat6& P) {
  x.head<3>() = 0.5 * (c.initial.r_min_m + c.initial.r_max_m);
  x.tail<3>() = 0.5 * (c.initial.v_min_mps + c.initial.v_max_mps);
  P.setZero();
  for (int i = 0; i < 3; ++i) {
    const double wr = c.initial.r_max_m[i] - c.initial.r_min_m[i], wv = c.initial.v_max_mps[i] - c.initial.v_min_mps[i];
    P(i, i) = std::max(wr * wr / 12.0, 1.0);  // uniform variance; never exactly known
    P(i + 3, i + 3) = std::max(wv * wv / 12.0, 0.01);
  }
}

Eigen::Vector2d terminal_xy_accel(const Vec3& v_est_mps, const Vec3& v_f_mps) {
  return (v_f_mps.head<2>() - v_est_mps.head<2>()) / kTerminalXyTauS;
}

TrnNavigator::TrnNavigator(std::shared_ptr<const ReferenceMap> map, const Config& config)
    : map_(std::move(map)),
      config_(config),
      localiser_(map_, PinholeCamera::from(config.camera), config.nav),
      filter_(NavFilterParams::from(config)) {}

void TrnNavigator::reset() {
  Vec6 x;
  Mat6 P;
  initial_estimate(config_, x, P);
  filter_.reset(x, P, config_.vehicle.wet_mass_kg);
  started_ = false;
  last_error_ = {};
}

void TrnNavigator::update(const Observation& obs, const Vec3& last_cmd_n) {
  if (started_) filter_.propagate(last_cmd_n, obs.t_s - last_t_s_);
  started_ = true;
  last_t_s_ = obs.t_s;
  const NavParams& np = config_.nav;
  const PinholeCamera cam = PinholeCamera::from(config_.camera);
  // Altimeter: z = ground under the estimate + altitude; the ground's uncertainty there is
  // its slope (at the beam's neighbourhood scale) times the horizontal uncertainty.
  const Vec3 r0 = filter_.r_m();
  if (obs.altimeter.valid) {
    const int lv = std::min(3, map_->radiance().levels() - 1);
    const double e = 4.0 * map_->level(0).res_m;
    const double g = map_->ground_z_m(r0.x(), r0.y());
    const double gx = (map_->ground_z_m(r0.x() + e, r0.y(), lv) - map_->ground_z_m(r0.x() - e, r0.y(), lv)) / (2 * e);
    const double gy = (map_->ground_z_m(r0.x(), r0.y() + e, lv) - map_->ground_z_m(r0.x(), r0.y() - e, lv)) / (2 * e);
    const Eigen::Vector2d grad(gx, gy);
    const double var = np.alt_sigma_m * np.alt_sigma_m + grad.dot(filter_.P().topLeftCorner<2, 2>() * grad);
    Vec6 hz = Vec6::Zero();
    hz(2) = 1.0;
    filter_.update_scalar(hz, g + obs.altimeter.altitude_m, var);
    Vec6 hv = Vec6::Zero();
    hv(5) = 1.0;
    filter_.update_scalar(hv, obs.altimeter.vz_mps, np.vz_sigma_mps * np.vz_sigma_mps);
  }

  // TRN fix of the frame, the camera's height taken over the mean ground of its footprint.
  NavStep step;
  const Vec3 r1 = filter_.r_m();
  if (obs.camera.size > 0) {
    step.fix = localiser_.locate(obs.camera, r1.head<2>(), filter_.P().topLeftCorner<2, 2>(), r1.z());
    if (step.fix.valid) step.fix_accepted = filter_.update_position_xy(step.fix.xy_m, step.fix.cov_m2);
  }

  const Vec3 r = filter_.r_m(), v = filter_.v_mps();
  last_error_.valid = true;
  last_error_.pos_m = (r - obs.truth.r_m).norm();
  last_error_.vel_mps = (v - obs.truth.v_mps).norm();
  if (on_step) {
    step.t_s = obs.t_s;
    const Vec3& rt = obs.truth.r_m;
    const double h0 = rt.z() - map_->ground_z_m(rt.x(), rt.y());
    step.true_alt_m = rt.z() - map_->ground_z_m(rt.x(), rt.y(), footprint_level(*map_, cam, h0));
    step.r_true_m = rt;
    step.v_true_mps = obs.truth.v_mps;
    step.r_est_m = r;
    step.v_est_mps = v;
    step.P = filter_.P();
    on_step(step);
  }
}

TrnZemZevGuidance::TrnZemZevGuidance(std::shared_ptr<const ReferenceMap> map, const Config& config)
    : nav_(std::move(map), config), np_(config.nav), zz_(zemzev_params(config)) {}

void TrnZemZevGuidance::reset(const Scenario&) {
  nav_.reset();
  last_cmd_n_.setZero();
}

Vec3 TrnZemZevGuidance::command_n(const Observation& obs) {
  nav_.update(obs, last_cmd_n_);
  const NavFilter& f = nav_.filter();
  const Vec3 r = f.r_m(), v = f.v_mps();
  const Vec3& g = f.params().gravity_mps2;
  const NavParams& np = np_;
  if (r.z() < np.terminal_descent_m) {
    // Terminal descent: ZEM/ZEV on an estimate that sits below the truth would pass the
    // target, turn back up and hover above the ground (its target is z = 0 crossed at
    // v_f); hold v_f instead until the crossing.
    last_cmd_n_ = f.m_kg() * ((zz_.v_f_mps - v) / 1.0 - g);
    return last_cmd_n_;
  }
  if (r.z() < np.terminal_xy_m) {
    // Horizontal: null the velocity only; vertical: ZEM/ZEV on the vertical alone (its
    // time-to-go from the full offset would grow with the horizontal offset left and
    // make it hover).
    const Vec3 rz(0.0, 0.0, r.z()), vz(0.0, 0.0, v.z());
    const double tgo_z = std::max(zz_.tgo_min_s, zemzev_time_to_go(rz, vz, g, zz_));
    Vec3 a = zemzev_acceleration(rz, vz, g, tgo_z, zz_);
    a.head<2>() = terminal_xy_accel(v, zz_.v_f_mps);
    last_cmd_n_ = f.m_kg() * a;
    return last_cmd_n_;
  }
  const double tgo = std::max(zz_.tgo_min_s, zemzev_time_to_go(r, v, g, zz_));
  last_cmd_n_ = f.m_kg() * zemzev_acceleration(r, v, g, tgo, zz_);
  return last_cmd_n_;
}

Observation estimated_observation(const Observation& obs, const NavFilter& f) {
  Observation e;  // no frame: the law reads the time and the state only
  e.t_s = obs.t_s;
  e.altimeter = obs.altimeter;
  e.truth.r_m = f.r_m();
  e.truth.v_mps = f.v_mps();
  e.truth.m_kg = f.m_kg();
  e.truth.gravity_mps2 = f.params().gravity_mps2;
  return e;
}

namespace {
AdaptiveParams adaptive_trn_params(const Config& config) {
  AdaptiveParams p = adaptive_params(config);
  p.identify_tol_frac = std::numeric_limits<double>::infinity();  // identification off (header)
  return p;
}
}  // namespace

TrnAdaptiveGuidance::TrnAdaptiveGuidance(std::shared_ptr<const ReferenceMap> map, const Config& config)
    : nav_(std::move(map), config), law_(adaptive_trn_params(config)) {}

void TrnAdaptiveGuidance::reset(const Scenario& scenario) {
  nav_.reset();
  law_.reset(scenario);
  last_cmd_n_.setZero();
}

Vec3 TrnAdaptiveGuidance::command_n(const Observation& obs) {
  nav_.update(obs, last_cmd_n_);
  last_cmd_n_ = law_.command_n(estimated_observation(obs, nav_.filter()));
  return last_cmd_n_;
}

}  // namespace pinpoint::nav

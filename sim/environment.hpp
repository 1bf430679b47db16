// The descent environment a guidance law or a trainer drives:
//   reset(scenario, noise_seed) -> first observation
//   step(thrust command [N])    -> observation, reward, done, info
// One guidance period per step (EpisodeParams::dt_s), RK4 substeps inside it, engine
// saturation, the z = 0 crossing interpolated inside the substep where it happens,
// propellant exhaustion, glide slope and time limit. Observations come from pluggable
// sensors. Not thread-safe: one Environment per thread (the Surface may be shared).
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/dynamics.hpp"
#include "sim/observation.hpp"
#include "sim/reward.hpp"
#include "common/rng.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor.hpp"
#include "sim/surface.hpp"

namespace pinpoint {

// Constraint-violation bits of an episode.
enum Violation : uint32_t {
  kViolationNone = 0,
  kViolationGlideSlope = 1u << 0,
  kViolationFuelExhausted = 1u << 1,
  kViolationTimeout = 1u << 2,
  kViolationOffTerrain = 1u << 3,  // a sensor looked past the terrain model (simulation limit)
};
// "none", or the names joined with '+', e.g. "glide_slope+fuel_exhausted".
std::string violation_names(uint32_t bits);

// Outcome of a finished episode. Terminal errors are taken at the z = 0 crossing when it
// happened, otherwise at the state where the episode was aborted.
struct EpisodeRecord {
  Scenario scenario;
  bool crossed = false;
  Vec3 r_f_m = Vec3::Zero();
  Vec3 v_f_mps = Vec3::Zero();
  double pos_err_m = 0.0;    // ||r_f||
  double vel_err_mps = 0.0;  // ||v_f - v_target||
  double fuel_kg = 0.0;
  double tf_s = 0.0;
  bool success = false;
  uint32_t violations = kViolationNone;
  double total_reward = 0.0;
  int64_t steps = 0;
  // The scenario's fuel optimum (sim/optimal/), when the run computed or read it: NaN
  // and "" otherwise; the status is optimal, infeasible or solver_failure.
  double fuel_opt_kg = std::numeric_limits<double>::quiet_NaN();
  std::string optimal_status;
  // Navigation error of a guidance flying an estimate (NavigatingGuidance::navigation_error at
  // the last step); NaN for laws on the true state.
  double nav_pos_err_m = std::nan("");
  double nav_vel_err_mps = std::nan("");
  // Error of a reported state estimate (EstimatingGuidance::estimate_error, the flight
  // network's read-out); NaN for laws without one.
  double est_pos_err_m = std::nan("");
  double est_vel_err_mps = std::nan("");
  // The runtime monitor's switch to its fallback (AssuredGuidance): monitored false for
  // guidance without one; switch_step -1 when the fallback never flew.
  bool monitored = false;
  int64_t switch_step = -1;
  std::string switch_reason;
};

struct StepInfo {
  Vec3 thrust_n = Vec3::Zero();  // delivered (saturated) thrust
  bool saturated = false;
  RewardTerms reward_terms{};
  uint32_t violations = kViolationNone;
};

struct StepResult {
  const Observation& obs;
  double reward;
  bool done;
  const StepInfo& info;
};

class Environment {
 public:
  Environment(const Config& config, std::shared_ptr<const Surface> surface,
              std::vector<std::unique_ptr<Sensor>> sensors);

  const Observation& reset(const Scenario& scenario, uint64_t noise_seed);
  StepResult step(const Vec3& thrust_command_n);

  bool done() const { return done_; }
  const State& state() const { return state_; }
  double time_s() const { return t_s_; }
  const Scenario& scenario() const { return scenario_; }
  const EngineLimits& engine() const { return engine_; }
  const DynamicsParams& dynamics() const { return dyn_; }
  const Config& config() const { return config_; }
  const Observation& observation() const { return obs_; }
  // Valid once done().
  const EpisodeRecord& record() const { return record_; }

 private:
  void observe();
  void finish(const State& terminal, double t_s, bool crossed, uint32_t violations);

  Config config_;
  std::shared_ptr<const Surface> surface_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
  Scenario scenario_;
  DynamicsParams dyn_;
  EngineLimits engine_;
  State state_;
  double t_s_ = 0.0;
  double m0_kg_ = 0.0;
  bool done_ = true;
  Rng rng_{0};
  Observation obs_;
  StepInfo info_;
  EpisodeRecord record_;
};

// The camera-less sensor set (spec §4; sim/world builds the set with the camera): the
// radar altimeter over the configured ground.
std::vector<std::unique_ptr<Sensor>> default_sensors(const Config& config);
std::shared_ptr<const Surface> flat_surface(const Config& config);

}  // namespace pinpoint

#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace pinpoint {

uint64_t episode_noise_seed(uint64_t seed, int64_t scenario_id) {
  // A stream family apart from the scenario draws (which use derive_seed(seed, i)).
  return derive_seed(derive_seed(seed, 0x6E6F697365ULL /* "noise" */), static_cast<uint64_t>(scenario_id));
}

EpisodeRecord fly_episode(Environment& env, Guidance& guidance, const Scenario& scenario, uint64_t noise_seed,
                          std::vector<TrajectoryRow>* trajectory) {
  const Observation* obs = &env.reset(scenario, noise_seed);
  guidance.reset(scenario);
  // Bounded: the environment ends every episode by its time limit.
  const auto max_steps =
      static_cast<int64_t>(std::ceil(env.config().episode.max_time_s / env.config().episode.dt_s)) + 2;
  for (int64_t k = 0; k < max_steps && !env.done(); ++k) {
    const State before = env.state();
    const double t_before = env.time_s();
    const AltimeterSample alt = obs->altimeter;
    const Vec3 cmd = guidance.command_n(*obs);
    const StepResult res = env.step(cmd);
    if (trajectory) {
      trajectory->push_back({t_before, before.r_m, before.v_mps, before.m_kg, cmd, res.info.thrust_n, res.reward,
                             alt.altitude_m, alt.vz_mps});
    }
    obs = &res.obs;
  }
  if (trajectory) {
    const State& s = env.state();
    trajectory->push_back(
        {env.time_s(), s.r_m, s.v_mps, s.m_kg, Vec3::Zero(), Vec3::Zero(), 0.0, std::nan(""), std::nan("")});
  }
  EpisodeRecord record = env.record();
  const auto* navigating = dynamic_cast<const NavigatingGuidance*>(&guidance);
  const NavigationError nav = navigating ? navigating->navigation_error() : NavigationError{};
  if (nav.valid) {
    record.nav_pos_err_m = nav.pos_m;
    record.nav_vel_err_mps = nav.vel_mps;
  }
  const auto* estimating = dynamic_cast<const EstimatingGuidance*>(&guidance);
  const NavigationError est = estimating ? estimating->estimate_error() : NavigationError{};
  if (est.valid) {
    record.est_pos_err_m = est.pos_m;
    record.est_vel_err_mps = est.vel_mps;
  }
  if (const auto* assured = dynamic_cast<const AssuredGuidance*>(&guidance)) {
    const AssuranceSwitch sw = assured->assurance_switch();
    record.monitored = sw.monitored;
    record.switch_step = sw.step;
    record.switch_reason = sw.reason;
  }
  return record;
}

std::vector<EpisodeRecord> run_batch(const std::vector<Scenario>& scenarios, uint64_t seed,
                                     const EnvironmentFactory& make_env, const GuidanceFactory& make_guidance,
                                     const BatchOptions& options) {
  std::vector<EpisodeRecord> out(scenarios.size());
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads =
      std::max(1, std::min<int>(options.threads > 0 ? options.threads : hw, static_cast<int>(scenarios.size())));
  std::atomic<size_t> next{0};
  std::atomic<size_t> finished{0};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    try {
      auto env = make_env();
      auto guidance = make_guidance();
      for (size_t i = next++; i < scenarios.size(); i = next++) {
        out[i] = fly_episode(*env, *guidance, scenarios[i], episode_noise_seed(seed, scenarios[i].id));
        const size_t done = ++finished;
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(done, scenarios.size());
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = scenarios.size();  // stop the others early
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  double sum = 0.0;
  s.max = v.front();
  for (double x : v) {
    sum += x;
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(v.size()));
  return s;
}

Summary summarize(const std::vector<EpisodeRecord>& records) {
  Summary s;
  s.episodes = records.size();
  std::vector<double> pos, vel, fuel, tf;
  size_t ok = 0;
  for (const auto& r : records) {
    pos.push_back(r.pos_err_m);
    vel.push_back(r.vel_err_mps);
    fuel.push_back(r.fuel_kg);
    tf.push_back(r.tf_s);
    ok += r.success ? 1 : 0;
    s.crossed += r.crossed ? 1 : 0;
    s.with_violations += r.violations != kViolationNone ? 1 : 0;
  }
  s.pos_err_m = stats_of(pos);
  s.vel_err_mps = stats_of(vel);
  s.fuel_kg = stats_of(fuel);
  s.tf_s = stats_of(tf);
  s.success_rate = records.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(records.size());
  return s;
}

}  // namespace pinpoint

// Flies batches of episodes: one Environment and one Guidance per worker thread, episodes
// handed out by index and results stored by index, so the outcome is the same bits
// whatever the thread count. Sensor noise of episode `id` comes from
// episode_noise_seed(seed, id).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "sim/environment.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

uint64_t episode_noise_seed(uint64_t seed, int64_t scenario_id);

// One row per guidance step of a recorded trajectory (state at the start of the step).
struct TrajectoryRow {
  double t_s;
  Vec3 r_m;
  Vec3 v_mps;
  double m_kg;
  Vec3 thrust_cmd_n;
  Vec3 thrust_n;
  double reward;
  double alt_meas_m;
  double vz_meas_mps;
};

// Flies one episode to its end; appends to `trajectory` when given (plus a last row
// with the terminal state and zero thrust).
EpisodeRecord fly_episode(Environment& env, Guidance& guidance, const Scenario& scenario, uint64_t noise_seed,
                          std::vector<TrajectoryRow>* trajectory = nullptr);

using EnvironmentFactory = std::function<std::unique_ptr<Environment>()>;

struct BatchOptions {
  int threads = 0;  // 0: hardware concurrency
  // Called from worker threads (serialised) after each finished episode.
  std::function<void(size_t done, size_t total)> progress;
};

std::vector<EpisodeRecord> run_batch(const std::vector<Scenario>& scenarios, uint64_t seed,
                                     const EnvironmentFactory& make_env, const GuidanceFactory& make_guidance,
                                     const BatchOptions& options = {});

struct Stats {
  double mean = 0.0;
  double std = 0.0;  // population standard deviation
  double max = 0.0;
};
Stats stats_of(const std::vector<double>& values);

struct Summary {
  size_t episodes = 0;
  Stats pos_err_m;
  Stats vel_err_mps;
  Stats fuel_kg;
  Stats tf_s;
  double success_rate = 0.0;
  size_t crossed = 0;
  size_t with_violations = 0;
};
Summary summarize(const std::vector<EpisodeRecord>& records);

}  // namespace pinpoint

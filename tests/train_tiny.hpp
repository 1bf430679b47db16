// tests/train_tiny.hpp - tiny configurations for the ground/train tests: short episodes,
// a few episodes per update, short windows (seconds per test on a shared machine).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "ground/train/agent.hpp"
#include "ground/train/train_config.hpp"
#include "ground/train/trainer.hpp"
#include "sim/config.hpp"

namespace pinpoint::train::test {

inline Config tiny_world(double max_time_s = 3.0) {
  Config c;
  c.episode.max_time_s = max_time_s;
  return c;
}

inline TrainConfig tiny_train(Mode mode) {
  TrainConfig t;
  t.mode = mode;
  t.episodes_per_update = 3;
  t.normaliser_warmup_episodes = 2;
  t.threads = 1;
  t.state_encoder_width = 16;
  t.ppo.epochs = 2;
  t.ppo.minibatches = 2;
  t.ppo.window = 6;
  t.ppo.lr = 1e-3;
  return t;
}

// Feeds an image-mode agent's input statistics one batch of 4 seeded random frames,
// altimeter samples (500-3500 m, 0 to -40 m/s) and critic inputs: offsets and scales that
// are not round numbers.
inline void feed_random_statistics(Agent& agent, Rng& rng) {
  std::vector<float> pixels(static_cast<std::size_t>(pinpoint::flight::kImagePixels) * 4), vec(2 * 4),
      critic(static_cast<std::size_t>(agent.critic_inputs()) * 4);
  for (float& p : pixels) p = static_cast<float>(rng.uniform());
  for (std::size_t i = 0; i < vec.size(); i += 2) {
    vec[i] = static_cast<float>(500.0 + 3000.0 * rng.uniform());
    vec[i + 1] = static_cast<float>(-40.0 * rng.uniform());
  }
  for (float& c : critic) c = static_cast<float>(rng.uniform());
  agent.update_statistics(pixels, vec, {}, critic);
}

// A fresh folder for one test's run (removed if it exists).
inline std::string tmpdir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("pinpoint_test_train_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

// The lines of a train.csv without its wall-time columns (the last kTimingColumns).
inline std::vector<std::string> rows_without_timing(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::size_t cut = line.size();
    for (int k = 0; k < kTimingColumns; ++k) cut = line.rfind(',', cut - 1);
    rows.push_back(line.substr(0, cut));
  }
  return rows;
}

}  // namespace pinpoint::train::test

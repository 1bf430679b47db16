// tests/train_tiny.hpp - tiny configurations for the ground/train tests: short episodes,
// a few episodes per update, short windows (seconds per test on a shared machine).
#pragma once

#include "ground/train/train_config.hpp"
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

}  // namespace pinpoint::train::test

// ground/train/train_config.hpp - the trainer's configuration: the `[train]` table of a
// TOML file (observation mode, rollout size, network widths the flight module does not
// fix, PPO and return hyper-parameters). Member initialisers are the defaults:
//   - KL target 0.008 and the 60-step GRU unroll (spec section 6);
//   - 10 episodes per update (the paper's); raise it for smoother gradients;
//   - one shared discount 0.99 for shaping and terminal reward unless gamma_terminal >= 0.
// The table lives in the same TOML file as the world's configuration: sim's parse_config
// passes over [train] (is_foreign_config_section), this parser reads only [train].
#pragma once

#include <cstdint>
#include <string>

#include "ground/ppo/ppo.hpp"

namespace pinpoint::train {

enum class Mode { kImage, kState };
const char* mode_name(Mode m);
// "image" / "state"; InputError otherwise (`where` names the source).
Mode parse_mode(const std::string& name, const std::string& where);

struct TrainConfig {
  Mode mode = Mode::kImage;
  int episodes_per_update = 10;    // paper: 10 episodes per iteration
  int threads = 1;                 // rollout workers (results depend on nothing but the seed)
  int normaliser_warmup_episodes = 10;  // rollout before update 0 that only seeds the statistics
  int state_encoder_width = 64;    // state mode: fc state -> width (tanh) before the GRU
  bool recurrent = true;           // state mode: false = GRU replaced by a feed-forward layer (ablation)
  // Rewards are multiplied by this before they reach the returns and the critic (the
  // episode returns in train.csv stay unscaled). The critic's linear output moves by
  // about lr per Adam step, so returns of O(100) take thousands of updates to fit at
  // scale 1; O(1) returns fit in tens.
  double reward_scale = 1.0;
  double init_log_std = -0.5;      // Gaussian head, every axis (actions in [-1, 1])
  double critic_hidden_gain = 1.4142135623730951;
  // Learning rate: ppo.lr, then linearly to lr_final over lr_decay_updates updates and
  // constant after (lr_final < 0 or lr_decay_updates = 0: constant ppo.lr).
  double lr_final = -1.0;
  int lr_decay_updates = 0;
  // Deterministic evaluation (policy mean) every eval_every updates (0: never) on the same
  // eval_episodes scenarios of their own stream family: DIR/eval.csv, and DIR/best.bin is
  // the checkpoint with the lowest score = mean ||r_f|| [m] + mean ||v_f - v_target|| [m/s].
  int eval_every = 25;
  int eval_episodes = 20;
  ppo::PpoConfig ppo{};
};

// The learning rate of update `update` (0-based) under the schedule above.
double learning_rate(const TrainConfig& c, std::int64_t update);

// Parses the [train] table of `toml_text` over the defaults (other tables are ignored).
// Unknown keys, wrong types and out-of-range values raise InputError naming source, line,
// key and value.
TrainConfig parse_train_config(const std::string& toml_text, const std::string& source);
TrainConfig load_train_config(const std::string& path);
// The complete [train] table; parse_train_config(train_config_toml(c)) reproduces c.
std::string train_config_toml(const TrainConfig& c);

}  // namespace pinpoint::train

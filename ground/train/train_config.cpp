#include "ground/train/train_config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "common/format.hpp"
#include "common/toml_table.hpp"

namespace pinpoint::train {

const char* mode_name(Mode m) { return m == Mode::kImage ? "image" : "state"; }

Mode parse_mode(const std::string& name, const std::string& where) {
  if (name == "image") return Mode::kImage;
  if (name == "state") return Mode::kState;
  throw InputError(where + ": mode '" + name + "' is not one of image, state");
}

namespace {

constexpr double kInf = kTomlInf;

// One row per [train] key (common/toml_table.hpp): parsing, checks and writing walk it.
const TomlTable<TrainConfig>& table() {
  static const TomlTable<TrainConfig> t = [] {
    TomlTable<TrainConfig> e;
    auto real = [&e](const char* k, std::function<double&(TrainConfig&)> g, double lo, double hi, const char* doc) {
      e.real("train", k, std::move(g), lo, hi, doc);
    };
    auto integer = [&e](const char* k, std::function<int&(TrainConfig&)> g, double lo, double hi, const char* doc) {
      e.integer("train", k, std::move(g), lo, hi, doc);
    };
    auto boolean = [&e](const char* k, std::function<bool&(TrainConfig&)> g, const char* doc) {
      e.boolean("train", k, std::move(g), doc);
    };
    e.choice(
        "train", "mode",
        [](TrainConfig& c, const std::string& v, const std::string& at) {
          c.mode = parse_mode(v, at + ": field 'train.mode'");
        },
        [](const TrainConfig& c) { return std::string(mode_name(c.mode)); }, "image or state");
    // clang-format off
    integer("episodes_per_update", [](TrainConfig& c) -> int& { return c.episodes_per_update; }, 1, 100000, "episodes collected per PPO update");
    integer("threads", [](TrainConfig& c) -> int& { return c.threads; }, 1, 256, "rollout worker threads");
    integer("normaliser_warmup_episodes", [](TrainConfig& c) -> int& { return c.normaliser_warmup_episodes; }, 0, 100000, "episodes that only seed the observation statistics");
    integer("state_encoder_width", [](TrainConfig& c) -> int& { return c.state_encoder_width; }, 1, 4096, "state mode: encoder width before the GRU");
    boolean("recurrent", [](TrainConfig& c) -> bool& { return c.recurrent; }, "GRU (true) or a feed-forward layer of equal width (false: the ablation, flown in-process, never exported)");
    boolean("context_inputs", [](TrainConfig& c) -> bool& { return c.context_inputs; }, "image mode: the vector branch also sees the previous command and the sun direction (weight format 4)");
    boolean("accel_residual_input", [](TrainConfig& c) -> bool& { return c.accel_residual_input; }, "image mode, with context_inputs: the vector branch also sees the vertical acceleration residual (weight format 6; flight/context.hpp)");
    real("reward_scale", [](TrainConfig& c) -> double& { return c.reward_scale; }, 1e-6, 100, "rewards are multiplied by this for the returns and the critic");
    real("init_log_std", [](TrainConfig& c) -> double& { return c.init_log_std; }, -10, 2, "initial log-std of the Gaussian head");
    real("critic_hidden_gain", [](TrainConfig& c) -> double& { return c.critic_hidden_gain; }, 1e-6, 10, "orthogonal-init gain of the critic's hidden layers");
    real("lr_final", [](TrainConfig& c) -> double& { return c.lr_final; }, -1, 1, "learning rate at the end of the decay (< 0: constant lr)");
    integer("lr_decay_updates", [](TrainConfig& c) -> int& { return c.lr_decay_updates; }, 0, 100000000, "updates of the linear lr decay (0: constant lr)");
    integer("eval_every", [](TrainConfig& c) -> int& { return c.eval_every; }, 0, 100000000, "deterministic evaluation every this many updates (0: never)");
    integer("eval_episodes", [](TrainConfig& c) -> int& { return c.eval_episodes; }, 1, 100000, "episodes of each deterministic evaluation");
    integer("keep_candidates", [](TrainConfig& c) -> int& { return c.keep_candidates; }, 0, 1000, "checkpoints of this many best-scoring evaluations kept as DIR/candidate_<update>.bin for pinpoint select (0: none)");
    integer("epochs", [](TrainConfig& c) -> int& { return c.ppo.epochs; }, 1, 1000, "PPO epochs per update");
    integer("minibatches", [](TrainConfig& c) -> int& { return c.ppo.minibatches; }, 1, 100000, "minibatches per epoch");
    integer("window", [](TrainConfig& c) -> int& { return c.ppo.window; }, 1, 100000, "GRU unroll (steps per training window)");
    real("lr", [](TrainConfig& c) -> double& { return c.ppo.lr; }, 1e-12, 1, "Adam learning rate");
    real("adam_beta1", [](TrainConfig& c) -> double& { return c.ppo.adam.beta1; }, 0, 0.999999, "Adam beta1");
    real("adam_beta2", [](TrainConfig& c) -> double& { return c.ppo.adam.beta2; }, 0, 0.999999999, "Adam beta2");
    real("adam_eps", [](TrainConfig& c) -> double& { return c.ppo.adam.eps; }, 1e-20, 1, "Adam epsilon");
    real("max_grad_norm", [](TrainConfig& c) -> double& { return c.ppo.max_grad_norm; }, 0, 1e6, "gradient-norm clip (0: none)");
    real("clip_init", [](TrainConfig& c) -> double& { return c.ppo.clip_init; }, 1e-6, 0.999, "initial PPO clip parameter");
    boolean("adaptive_clip", [](TrainConfig& c) -> bool& { return c.ppo.adaptive_clip; }, "adapt the clip towards kl_target");
    real("kl_target", [](TrainConfig& c) -> double& { return c.ppo.kl_target; }, 0, 10, "KL target of the adaptive clip");
    real("clip_min", [](TrainConfig& c) -> double& { return c.ppo.clip_min; }, 1e-6, 0.999, "lowest adapted clip");
    real("clip_max", [](TrainConfig& c) -> double& { return c.ppo.clip_max; }, 1e-6, 0.999, "highest adapted clip");
    real("clip_adapt_above", [](TrainConfig& c) -> double& { return c.ppo.clip_adapt_above; }, 1, 100, "KL band factor of the clip adaptation");
    real("clip_adapt_factor", [](TrainConfig& c) -> double& { return c.ppo.clip_adapt_factor; }, 1, 100, "clip multiplier per adaptation");
    real("kl_stop_factor", [](TrainConfig& c) -> double& { return c.ppo.kl_stop_factor; }, 0, 1000, "early stop at this multiple of kl_target (0: never)");
    real("value_coef", [](TrainConfig& c) -> double& { return c.ppo.value_coef; }, 0, 100, "weight of the value loss");
    real("entropy_coef", [](TrainConfig& c) -> double& { return c.ppo.entropy_coef; }, 0, 10, "weight of the entropy bonus");
    integer("update_shards", [](TrainConfig& c) -> int& { return c.ppo.shards; }, 1, 64, "pieces of each minibatch computed in parallel on the worker threads (results depend on it, not on threads)");
    boolean("normalise_advantages", [](TrainConfig& c) -> bool& { return c.ppo.normalise_advantages; }, "advantage normalisation");
    real("gamma", [](TrainConfig& c) -> double& { return c.ppo.returns.gamma; }, 0, 1, "discount of the shaping reward");
    real("gamma_terminal", [](TrainConfig& c) -> double& { return c.ppo.returns.gamma_terminal; }, -1, 1, "discount of the terminal bonus (< 0: gamma)");
    boolean("gae", [](TrainConfig& c) -> bool& { return c.ppo.returns.gae; }, "GAE(lambda) advantages");
    real("lambda", [](TrainConfig& c) -> double& { return c.ppo.returns.lambda; }, 0, 1, "GAE lambda");
    e.choice(
        "train", "teacher",
        [](TrainConfig& c, const std::string& v, const std::string& at) {
          if (v.empty()) throw InputError(at + ": field 'train.teacher' is empty (none, zemzev, zemzev-informed, zemzev-revealed, zemzev-probing, zemzev-lean, zemzev-probing-lean (each ZEM/ZEV law also with the suffix -hold), adaptive, adaptive-informed or a checkpoint path)");
          c.teacher = v;
        },
        [](const TrainConfig& c) { return c.teacher; }, "privileged teacher: none, zemzev, zemzev-informed, zemzev-revealed, zemzev-probing, zemzev-lean, zemzev-probing-lean (each ZEM/ZEV law also with the suffix -hold), adaptive, adaptive-informed or the path of a state-mode checkpoint");
    e.choice(
        "train", "teacher_checksum",
        [](TrainConfig& c, const std::string& v, const std::string&) { c.teacher_checksum = v; },
        [](const TrainConfig& c) { return c.teacher_checksum; }, "recorded by the run: the teacher checkpoint's checksum (a resume refuses another file)");
    integer("imitation_updates", [](TrainConfig& c) -> int& { return c.imitation_updates; }, 0, 100000000, "updates of pure imitation (DAgger) before PPO");
    real("teacher_share_halflife", [](TrainConfig& c) -> double& { return c.teacher_share_halflife; }, 1e-9, 1e9, "updates in which the teacher's share of episodes halves");
    real("imitation_coef", [](TrainConfig& c) -> double& { return c.imitation_coef; }, 0, 100, "weight of the imitation loss");
    integer("imitation_anneal_updates", [](TrainConfig& c) -> int& { return c.imitation_anneal_updates; }, 0, 100000000, "PPO updates over which the imitation weight falls to 0");
    real("imitation_noise", [](TrainConfig& c) -> double& { return c.imitation_noise; }, 0, 10, "std of the noise on executed actions during imitation");
    boolean("saturate_labels", [](TrainConfig& c) -> bool& { return c.saturate_labels; }, "label the thrust the teacher's command delivers (each axis and the norm within Tmax), not the command");
    real("aux_coef", [](TrainConfig& c) -> double& { return c.aux_coef; }, 0, 100, "weight of the auxiliary r, v regression from the GRU state (0: no head)");
    boolean("aux_failure", [](TrainConfig& c) -> bool& { return c.aux_failure; }, "the auxiliary head also regresses the engine failure axis and factor");
    real("hard_failure_share", [](TrainConfig& c) -> double& { return c.hard_failure_share; }, 0, 1, "share of training episodes whose failure is moved onto the vertical axis");
    e.choice(
        "train", "critic",
        [](TrainConfig& c, const std::string& v, const std::string& at) {
          if (v != "paper" && v != "privileged") {
            throw InputError(at + ": field 'train.critic' = '" + v + "' is not one of paper, privileged");
          }
          c.critic = v;
        },
        [](const TrainConfig& c) { return c.critic; }, "critic inputs: paper or privileged");
    e.choice(
        "train", "frame_norm",
        [](TrainConfig& c, const std::string& v, const std::string& at) {
          if (v != "none" && v != "standardise") {
            throw InputError(at + ": field 'train.frame_norm' = '" + v + "' is not one of none, standardise");
          }
          c.frame_norm = v;
        },
        [](const TrainConfig& c) { return c.frame_norm; }, "image mode: per-frame normalisation in the flight module: none or standardise");
    real("altitude_norm_range_m", [](TrainConfig& c) -> double& { return c.altitude_norm_range_m; }, 0, 1e5, "image mode: altitude input u = (alt - altitude_norm_offset_m) / this (0: the running mean and deviation)");
    real("altitude_norm_offset_m", [](TrainConfig& c) -> double& { return c.altitude_norm_offset_m; }, -1e5, 1e5, "image mode: the altitude input's offset when altitude_norm_range_m > 0");
    real("terminal_altitude_range_m", [](TrainConfig& c) -> double& { return c.terminal_altitude_range_m; }, 0, 1e5, "image mode, with accel_residual_input: a second altitude input u = tanh((alt - terminal_altitude_offset_m) / this), weight format 7 (0: off)");
    real("terminal_altitude_offset_m", [](TrainConfig& c) -> double& { return c.terminal_altitude_offset_m; }, -1e5, 1e5, "image mode: the terminal altitude input's centre, the altimeter's reading at the target [m]");
    // clang-format on
    return e;
  }();
  return t;
}

}  // namespace

TrainConfig parse_train_config(const std::string& toml_text, const std::string& source) {
  TrainConfig c;
  // The world's sections of the same file are sim/config's.
  table().parse(toml_text, source, c, [](const std::string& section) { return section != "train"; });
  if (!c.has_teacher() && (c.imitation_updates > 0 || c.imitation_anneal_updates > 0)) {
    throw InputError(source +
                     ": [train] imitation_updates / imitation_anneal_updates need a teacher (train.teacher = "
                     "\"none\")");
  }
  if (c.aux_failure && c.aux_coef <= 0.0) {
    throw InputError(source + ": [train] aux_failure = true needs the auxiliary head (train.aux_coef = 0)");
  }
  if (c.accel_residual_input && (!c.context_inputs || c.mode != Mode::kImage)) {
    throw InputError(source +
                     ": [train] accel_residual_input = true needs mode = \"image\" and context_inputs = true (the "
                     "residual is the context's last input)");
  }
  if (c.terminal_altitude_range_m > 0.0 && c.terminal_altitude_range_m < 0.01) {
    throw InputError(source + ": [train] terminal_altitude_range_m = " + std::to_string(c.terminal_altitude_range_m) +
                     ": expected 0 (off) or at least 0.01 m");
  }
  if (c.terminal_altitude_range_m > 0.0 && !c.accel_residual_input) {
    throw InputError(source + ": [train] terminal_altitude_range_m = " + std::to_string(c.terminal_altitude_range_m) +
                     " needs accel_residual_input = true (the terminal altitude is the vector's last input, after "
                     "the context)");
  }
  const std::string err = c.ppo.validate();
  if (!err.empty()) throw InputError(source + ": [train] " + err);
  return c;
}

double learning_rate(const TrainConfig& c, std::int64_t update) {
  if (c.lr_final < 0.0 || c.lr_decay_updates <= 0) return c.ppo.lr;
  const double f = std::min(1.0, static_cast<double>(update) / static_cast<double>(c.lr_decay_updates));
  return c.ppo.lr + (c.lr_final - c.ppo.lr) * f;
}

UpdateSchedule update_schedule(const TrainConfig& c, std::int64_t update) {
  UpdateSchedule s;
  s.terms.aux = c.aux_coef;
  if (!c.has_teacher()) return s;
  const double u = static_cast<double>(update);
  if (update < c.imitation_updates) {
    s.imitation_only = true;
    s.teacher_share = std::pow(0.5, u / c.teacher_share_halflife);
    s.terms.policy_gradient = 0.0;
    s.terms.imitation = c.imitation_coef;
  } else if (c.imitation_anneal_updates > 0) {
    const double f = (u - c.imitation_updates) / static_cast<double>(c.imitation_anneal_updates);
    s.terms.imitation = c.imitation_coef * std::max(0.0, 1.0 - f);
  }
  return s;
}

TrainConfig load_train_config(const std::string& path) {
  check_readable_file(path, "a training configuration file");  // a folder would read as an empty file: the defaults
  return parse_train_config(read_file(path, "training configuration file"), path);
}

std::string train_config_toml(const TrainConfig& config) { return table().write(config, false, TomlQuotes::kBasic); }

}  // namespace pinpoint::train

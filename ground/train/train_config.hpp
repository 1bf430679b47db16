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
#include "sim/zemzev.hpp"

namespace pinpoint::train {

enum class Mode { kImage, kState };
const char* mode_name(Mode m);
// "image" / "state"; InputError otherwise (`where` names the source).
Mode parse_mode(const std::string& name, const std::string& where);

struct TrainConfig {
  Mode mode = Mode::kImage;
  int episodes_per_update = 10;         // paper: 10 episodes per iteration
  int threads = 1;                      // rollout workers (results depend on nothing but the seed)
  int normaliser_warmup_episodes = 10;  // rollout before update 0 that only seeds the statistics
  int state_encoder_width = 64;         // state mode: fc state -> width (tanh) before the GRU
  bool recurrent = true;  // false = GRU replaced by a feed-forward layer of equal width (ablation; not exportable)
  // Image mode: the network is given the context of flight::PolicyContext (its previous
  // command and the sun direction) besides the altimeter; false = the networks before.
  bool context_inputs = false;
  // Image mode, with context_inputs: the context's vertical acceleration residual too
  // (flight/context.hpp); false = the networks before weight format 6.
  bool accel_residual_input = false;
  // Rewards are multiplied by this before they reach the returns and the critic (the
  // episode returns in train.csv stay unscaled). The critic's linear output moves by
  // about lr per Adam step, so returns of O(100) take thousands of updates to fit at
  // scale 1; O(1) returns fit in tens.
  double reward_scale = 1.0;
  double init_log_std = -0.5;  // Gaussian head, every axis (actions in [-1, 1])
  double critic_hidden_gain = 1.4142135623730951;
  // Learning rate: ppo.lr, then linearly to lr_final over lr_decay_updates updates and
  // constant after (lr_final < 0 or lr_decay_updates = 0: constant ppo.lr).
  double lr_final = -1.0;
  int lr_decay_updates = 0;
  // Deterministic evaluation (policy mean) every eval_every updates (0: never) on the same
  // eval_episodes scenarios of their own stream family: DIR/eval.csv, and DIR/best.bin is
  // the checkpoint with the lowest score = mean ||r_f|| [m] + mean ||v_f - v_target|| [m/s]
  // + 1000 x the share of episodes that did not land (trainer.hpp eval_score).
  int eval_every = 25;
  int eval_episodes = 20;
  // The checkpoints of the keep_candidates best-scoring evaluations stay in
  // DIR/candidate_<update>.bin (0: none): a 40-episode score is noisy (neighbouring
  // evaluations of one run swing between 0 % and 95 % landed), so the final pick is made by
  // pinpoint select on a few hundred validation episodes among these, not by best.bin alone.
  int keep_candidates = 8;
  // Privileged training (training only: nothing of it flies). Defaults = the paper's
  // reward-only PPO. The schedule over updates u = 0, 1, ...:
  //   u < imitation_updates (pure imitation, DAgger): each episode is flown by the teacher
  //     with probability beta(u) = 0.5^(u / teacher_share_halflife), else by the student's
  //     mean; either way the executed action gets N(0, imitation_noise^2) per axis, every
  //     step is labelled with the teacher's action on the true state, and the loss is
  //     imitation_coef * L_im (+ value + aux), no policy gradient;
  //   then PPO (student only, sampled actions) with the imitation weight falling linearly
  //     from imitation_coef to 0 over imitation_anneal_updates updates.
  // teacher: "none", "zemzev" (ZEM/ZEV on the true state, the episode's true gravity and
  // mass), "zemzev-informed" (the same told the failure: sim/zemzev.hpp), "zemzev-revealed"
  // (told it, but acting on it only once the motion has shown the failed axis at its cap),
  // "adaptive" (the failure-adaptive guidance on the true state, which identifies
  // the failure and re-plans near the fuel optimum: ~1.4 s of CPU per episode; its
  // identification compares its own command with the motion, which is the student's when
  // the student flies), "adaptive-informed" (the same told the failure by the scenario:
  // labels right whoever flies) or the path of a state-mode training checkpoint (its mean
  // action).
  std::string teacher = "none";
  // Recorded by a run with a checkpoint teacher: its checksum (the file's trailer), so a
  // resume refuses a teacher file that was replaced. Empty: not recorded yet.
  std::string teacher_checksum;
  int imitation_updates = 0;
  double teacher_share_halflife = 50.0;
  double imitation_coef = 1.0;
  int imitation_anneal_updates = 0;
  double imitation_noise = 0.05;
  // Labels the thrust the teacher's command would deliver (the flight module's
  // action_to_thrust: each axis within Tmax, the norm within Tmax) instead of the command
  // itself. Why: the terminal hold's law asks up to tens of Tmax of a student that reaches
  // 5 m off its profile; 0.9 % of such steps carried 47.5 % of the squared imitation error
  // of the hold student (tools/report/imitation_gap.py), and the student imitated the rest
  // of the descent, its failures among them, worse. Off: the run of an older recipe, bit
  // for bit.
  bool saturate_labels = false;
  // Weight of the auxiliary head's regression of the true r, v from the GRU state
  // (ppo_loss.hpp); 0: no head.
  double aux_coef = 0.0;
  // The auxiliary head also regresses the engine failure (axis one-hot and thrust
  // shortfall, ppo_loss.hpp): it teaches the GRU state to identify the failure.
  bool aux_failure = false;
  // Share of training episodes (not evaluations) whose failure is moved onto the vertical
  // axis, factor uniform in the configured range: the failures the policies miss, seen
  // more often (drawn per episode from its own stream; 0: the configured dispersions).
  double hard_failure_share = 0.0;
  // Critic inputs: "paper" (v - v_targ, tgo, z: spec section 5) or "privileged" (those and
  // the true r, v, m, gravity and mass scales, failure axis one-hot and factor, time).
  std::string critic = "paper";
  // Image mode: the flight module's per-frame normalisation of the camera frame
  // (flight::FrameNorm, exported with the weights): "none" or "standardise".
  std::string frame_norm = "none";
  // Image mode: the altitude input's normalisation, exported with the weights. 0: the
  // running mean and deviation of the training altitudes (about 2 000 m and 800 m, so a
  // metre is a thousandth of the input). Else u = (alt - altitude_norm_offset_m) /
  // altitude_norm_range_m: about the target's height above the ground, on a range that
  // resolves its last metres (the fixed-point input holds up to 16).
  double altitude_norm_range_m = 0.0;
  double altitude_norm_offset_m = 0.0;
  // Image mode, with accel_residual_input: a second altitude input, u = tanh((alt -
  // terminal_altitude_offset_m) / terminal_altitude_range_m) (weight format 7), fine over
  // the last tens of metres above the target's height and bounded above them, beside the
  // first, which spans the descent. 0: off (the input is 0; the networks before).
  double terminal_altitude_range_m = 0.0;
  double terminal_altitude_offset_m = 1000.0;  // the altimeter at the target (spec section 3)
  ppo::PpoConfig ppo{};

  bool privileged_critic() const { return critic == "privileged"; }
  bool has_teacher() const { return teacher != "none"; }
  // A guidance law named by the teacher key, not a checkpoint file.
  bool builtin_teacher() const {
    return is_zemzev_law(teacher) || teacher == "adaptive" || teacher == "adaptive-informed";
  }
};

// The weights of the loss terms and the teacher's share of update `update` (0-based)
// under the privileged-training schedule above.
struct UpdateSchedule {
  double teacher_share = 0.0;
  bool imitation_only = false;
  ppo::UpdateTerms terms;
};
UpdateSchedule update_schedule(const TrainConfig& c, std::int64_t update);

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

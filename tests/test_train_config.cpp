// ground/train/train_config: defaults, round trip, [train] overrides, error messages.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "ground/train/train_config.hpp"
#include "sim/config.hpp"
#include "common/error.hpp"
#include "common/file.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
std::string error_of(const std::string& text) {
  try {
    (void)parse_train_config(text, "t.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TrainConfig, DefaultsAreTheSpecs) {
  const TrainConfig c;
  EXPECT_EQ(c.ppo.kl_target, 0.008);
  EXPECT_EQ(c.ppo.window, 60);
  EXPECT_EQ(c.episodes_per_update, 10);
  EXPECT_EQ(c.mode, Mode::kImage);
}

TEST(TrainConfig, RoundTripsThroughToml) {
  TrainConfig c;
  c.mode = Mode::kState;
  c.episodes_per_update = 17;
  c.ppo.lr = 1.25e-4;
  c.ppo.returns.gamma_terminal = 0.999;
  c.ppo.adaptive_clip = false;
  const TrainConfig d = parse_train_config(train_config_toml(c), "rt");
  EXPECT_EQ(train_config_toml(c), train_config_toml(d));
  EXPECT_EQ(d.mode, Mode::kState);
  EXPECT_EQ(d.episodes_per_update, 17);
  EXPECT_EQ(d.ppo.lr, 1.25e-4);
  EXPECT_FALSE(d.ppo.adaptive_clip);
}

TEST(TrainConfig, OverridesOnlyTheTrainTable) {
  const TrainConfig c = parse_train_config("[vehicle]\nisp_s = 1.0\n[train]\nepochs = 7\ngamma = 0.97\n", "t.toml");
  EXPECT_EQ(c.ppo.epochs, 7);
  EXPECT_EQ(c.ppo.returns.gamma, 0.97);
  EXPECT_EQ(parse_train_config("", "empty").ppo.epochs, TrainConfig{}.ppo.epochs);
}

TEST(TrainConfig, ErrorsNameFileLineKeyAndValue) {
  const std::string range = error_of("[train]\n\nepochs = 0\n");
  EXPECT_NE(range.find("t.toml:3"), std::string::npos) << range;
  EXPECT_NE(range.find("train.epochs"), std::string::npos) << range;
  EXPECT_NE(range.find("= 0"), std::string::npos) << range;
  EXPECT_NE(error_of("[train]\nbogus = 1\n").find("unknown configuration key 'train.bogus'"), std::string::npos);
  EXPECT_NE(error_of("[train]\nlr = \"fast\"\n").find("must be a number"), std::string::npos);
  EXPECT_NE(error_of("[train]\nmode = \"pixels\"\n").find("pixels"), std::string::npos);
  EXPECT_NE(error_of("[train]\ngae = true\ngamma_terminal = 0.9\n").find("[train]"), std::string::npos);
  EXPECT_NE(error_of("[train\n").find("TOML syntax error"), std::string::npos);
}

// One file for both: the simulator's parser passes over [train] (is_foreign_config_section)
// and the trainer's reads only [train].
TEST(TrainConfig, OneFileServesSimulatorAndTrainer) {
  const std::string text = "[vehicle]\nisp_s = 300.0\n[train]\nepochs = 3\n";
  EXPECT_EQ(parse_config(text, "c.toml").vehicle.isp_s, 300.0);
  EXPECT_EQ(parse_train_config(text, "c.toml").ppo.epochs, 3);
  EXPECT_TRUE(is_foreign_config_section("train"));
}

TEST(TrainConfig, PrivilegedTrainingKeysParseCheckAndRoundTrip) {
  const TrainConfig d;
  EXPECT_FALSE(d.has_teacher());  // the paper's reward-only PPO is the default
  EXPECT_FALSE(d.privileged_critic());
  EXPECT_EQ(d.aux_coef, 0.0);
  const TrainConfig c = parse_train_config(
      "[train]\nteacher = \"runs/a \\\"b\\\".bin\"\nimitation_updates = 40\nteacher_share_halflife = 10.0\n"
      "imitation_anneal_updates = 20\naux_coef = 0.5\ncritic = \"privileged\"\n",
      "p.toml");
  EXPECT_EQ(c.teacher, "runs/a \"b\".bin");
  EXPECT_EQ(c.imitation_updates, 40);
  EXPECT_TRUE(c.privileged_critic());
  const TrainConfig r = parse_train_config(train_config_toml(c), "rt");
  EXPECT_EQ(r.teacher, c.teacher);
  EXPECT_EQ(train_config_toml(r), train_config_toml(c));
  EXPECT_NE(error_of("[train]\ncritic = \"oracle\"\n").find("'train.critic' = 'oracle'"), std::string::npos);
  EXPECT_NE(error_of("[train]\nteacher = \"\"\n").find("train.teacher"), std::string::npos);
  EXPECT_NE(error_of("[train]\nimitation_updates = 5\n").find("need a teacher"), std::string::npos);
  EXPECT_NE(error_of("[train]\nteacher = 3\n").find("must be a string"), std::string::npos);
}

TEST(TrainConfig, UpdateScheduleHalvesTheTeacherShareThenAnnealsTheImitationWeight) {
  TrainConfig c;
  c.aux_coef = 0.25;
  UpdateSchedule s = update_schedule(c, 0);  // no teacher: plain PPO (+ aux)
  EXPECT_FALSE(s.imitation_only);
  EXPECT_EQ(s.terms.policy_gradient, 1.0);
  EXPECT_EQ(s.terms.imitation, 0.0);
  EXPECT_EQ(s.terms.aux, 0.25);
  c.teacher = "zemzev";
  c.imitation_updates = 30;
  c.teacher_share_halflife = 10.0;
  c.imitation_coef = 2.0;
  c.imitation_anneal_updates = 8;
  s = update_schedule(c, 0);
  EXPECT_TRUE(s.imitation_only);
  EXPECT_EQ(s.teacher_share, 1.0);
  EXPECT_EQ(s.terms.policy_gradient, 0.0);
  EXPECT_EQ(s.terms.imitation, 2.0);
  EXPECT_NEAR(update_schedule(c, 10).teacher_share, 0.5, 1e-15);
  EXPECT_NEAR(update_schedule(c, 20).teacher_share, 0.25, 1e-15);
  s = update_schedule(c, 30);  // PPO from here: student only, imitation weight falling
  EXPECT_FALSE(s.imitation_only);
  EXPECT_EQ(s.teacher_share, 0.0);
  EXPECT_EQ(s.terms.policy_gradient, 1.0);
  EXPECT_EQ(s.terms.imitation, 2.0);
  EXPECT_NEAR(update_schedule(c, 34).terms.imitation, 1.0, 1e-15);
  EXPECT_EQ(update_schedule(c, 38).terms.imitation, 0.0);
  EXPECT_EQ(update_schedule(c, 1000).terms.imitation, 0.0);
  EXPECT_EQ(update_schedule(c, 1000).terms.aux, 0.25);
}

// The table writes what it always wrote: a recorded run's train.toml comes back byte for
// byte, plus the keys added since the run was recorded, at their defaults.
TEST(TrainConfig, RecordedRunTrainTomlIsWrittenBackByteForByte) {
  const std::string path = std::string(PINPOINT_SOURCE_DIR) + "/docs/results/runs/image_privileged/train.toml";
  const std::string text = read_file(path, "the recorded training configuration");
  std::string expected = text;
  const std::string before = "critic = \"privileged\"\n";
  ASSERT_NE(expected.find(before), std::string::npos);
  expected.insert(expected.find(before), "aux_failure = false\nhard_failure_share = 0.0\n");
  // Keys added since the run was recorded, at their defaults.
  expected.insert(expected.find(before) + before.size(),
                  "frame_norm = \"none\"\naltitude_norm_range_m = 0.0\naltitude_norm_offset_m = 0.0\n"
                  "terminal_altitude_range_m = 0.0\nterminal_altitude_offset_m = 1000.0\n");
  const std::string recurrent = "recurrent = true\n";
  ASSERT_NE(expected.find(recurrent), std::string::npos);
  expected.insert(expected.find(recurrent) + recurrent.size(),
                  "context_inputs = false\naccel_residual_input = false\n");
  const std::string noise = "imitation_noise = 0.05\n";
  ASSERT_NE(expected.find(noise), std::string::npos);
  expected.insert(expected.find(noise) + noise.size(), "saturate_labels = false\n");
  const std::string teacher = "teacher = \"zemzev\"\n";
  ASSERT_NE(expected.find(teacher), std::string::npos);
  expected.insert(expected.find(teacher) + teacher.size(), "teacher_checksum = \"\"\n");
  const std::string eval_episodes = "eval_episodes = 40\n";
  ASSERT_NE(expected.find(eval_episodes), std::string::npos);
  expected.insert(expected.find(eval_episodes) + eval_episodes.size(), "keep_candidates = 8\n");
  EXPECT_EQ(train_config_toml(parse_train_config(text, path)), expected);
}

// Property: every [train] key at and beyond its range ends and at the special values is
// taken or refused with InputError naming the source - never another exception.
TEST(TrainConfig, EveryKeyAtItsEndsIsAcceptedOrRefusedCleanly) {
  const std::vector<std::string> values = {"0",
                                           "-0.0",
                                           "1e308",
                                           "-1e308",
                                           "nan",
                                           "inf",
                                           "-inf",
                                           "9223372036854775807",
                                           "-9223372036854775808",
                                           "18446744073709551616",
                                           "-1",
                                           "1e-320",
                                           "0.5",
                                           "\"x\"",
                                           "true",
                                           "[1, 2]",
                                           "\"a\\nb\""};
  int tried = 0, refused = 0;
  std::istringstream in(train_config_toml(TrainConfig{}));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == '[') continue;
    const std::string key = line.substr(0, line.find(" = "));
    for (const std::string& v : values) {
      ++tried;
      const std::string text = "[train]\n" + key + " = " + v + "\n";
      try {
        const TrainConfig c = parse_train_config(text, "gen.toml");
        // What is taken is written back as a table that parses to the same.
        EXPECT_EQ(train_config_toml(parse_train_config(train_config_toml(c), "back")), train_config_toml(c)) << text;
      } catch (const InputError& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find("gen.toml"), std::string::npos) << text << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << text << "threw " << e.what();
      }
    }
  }
  std::printf("generated [train] values: %d tried, %d refused cleanly, the rest taken\n", tried, refused);
  EXPECT_GT(tried, 500);
}

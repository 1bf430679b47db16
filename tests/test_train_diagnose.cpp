// ground/train/diagnose: the auxiliary head's error profile of a checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "ground/train/diagnose.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/trainer.hpp"
#include "common/error.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
struct TinyRun {
  Checkpoint ck;
  EvalRow eval;  // the trainer's own deterministic evaluation of that checkpoint
};
TinyRun tiny_run(double aux_coef, const std::string& name, int eval_episodes = 3) {
  const Config world = test::tiny_world(3.0);
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.aux_coef = aux_coef;
  tc.eval_episodes = eval_episodes;
  const auto d = std::filesystem::temp_directory_path() / ("pinpoint_test_diagnose_" + name);
  std::filesystem::remove_all(d);
  Trainer t(world, tc, 5, d.string(), flat_environment_factory(world));
  t.run(Budget{1, -1.0});
  return {t.checkpoint(), t.evaluate()};
}
Checkpoint tiny_checkpoint(double aux_coef, const std::string& name) { return tiny_run(aux_coef, name).ck; }
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }  // an empty band is NaN
}  // namespace

TEST(Diagnose, ProfileCoversEveryStepAndMatchesTheTrainersEvaluation) {
  const TinyRun run = tiny_run(0.5, "aux");
  const Checkpoint& ck = run.ck;
  const auto factory = [](const Config& c) { return flat_environment_factory(c); };
  const AuxProfile p = aux_profile(ck, "ck", factory, 3, 1);
  EXPECT_EQ(p.episodes, 3);
  double n = 0.0;
  for (int k = 0; k < kAuxBins; ++k) n += p.aux.n[k];
  EXPECT_GT(n, 0.0);
  // The same flights as the trainer's own deterministic evaluation (same family, same
  // policy mean, same bits): its terminal errors and every band of the head's error.
  EXPECT_EQ(p.pos_mean_m, run.eval.pos_mean);
  EXPECT_EQ(p.vel_mean_mps, run.eval.vel_mean);
  for (int b = 0; b < kAuxBands; ++b) {
    EXPECT_TRUE(same(p.aux.pos_rmse(b), run.eval.aux.pos_rmse(b))) << b;
    EXPECT_TRUE(same(p.aux.vel_rmse(b), run.eval.aux.vel_rmse(b))) << b;
  }
  // And on any thread count.
  const AuxProfile q = aux_profile(ck, "ck", factory, 3, 2);
  EXPECT_EQ(p.pos_mean_m, q.pos_mean_m);
  EXPECT_EQ(p.aux.pos_rmse(kAuxBands - 1), q.aux.pos_rmse(kAuxBands - 1));
  const std::string csv = aux_profile_csv(p);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "z_lo_m,z_hi_m,steps,pos_rmse_m,vel_rmse_mps");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_GE(rows, 1);
}

TEST(Diagnose, RefusesACheckpointWithoutAuxiliaryHead) {
  const Checkpoint ck = tiny_checkpoint(0.0, "noaux");
  try {
    aux_profile(
        ck, "plain.bin", [](const Config& c) { return flat_environment_factory(c); }, 1, 1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.bin: the checkpoint has no auxiliary state head"), std::string::npos);
  }
}

// A head that regresses the failure reports its identification per time bin over the
// steps of failure episodes (every episode fails here); a head without it reports none.
TEST(Diagnose, FailureReadOutAgainstTimeSinceTheStart) {
  Config world = test::tiny_world(3.0);
  world.dispersion.failure_probability = 1.0;
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.aux_coef = 0.5;
  tc.aux_failure = true;
  const auto d = std::filesystem::temp_directory_path() / "pinpoint_test_diagnose_failure";
  std::filesystem::remove_all(d);
  Trainer t(world, tc, 5, d.string(), flat_environment_factory(world));
  t.run(Budget{1, -1.0});
  const auto factory = [](const Config& c) { return flat_environment_factory(c); };
  const AuxProfile p = aux_profile(t.checkpoint(), "ck", factory, 4, 1);
  ASSERT_TRUE(p.failure_head);
  double steps = 0.0;
  for (int k = 0; k < kFailureIdBins; ++k) {
    steps += p.aux.failure.n[k];
    EXPECT_LE(p.aux.failure.axis_right[k], p.aux.failure.n[k]);
    if (k >= 2) {
      EXPECT_EQ(p.aux.failure.n[k], 0.0) << "3 s episodes reach no later bin";
    }
  }
  double all = 0.0;
  for (int k = 0; k < kAuxBins; ++k) all += p.aux.n[k];
  EXPECT_EQ(steps, all);  // every step of every (failed) episode
  const std::string csv = failure_id_csv(p);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_lo_s,t_hi_s,steps,axis_accuracy,factor_abs_err_mean");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header, [0, 2), [2, 5)
  const AuxProfile q = aux_profile(tiny_checkpoint(0.5, "nofail"), "ck", factory, 2, 1);
  EXPECT_FALSE(q.failure_head);
  EXPECT_EQ(q.aux.failure.n[0], 0.0);
}

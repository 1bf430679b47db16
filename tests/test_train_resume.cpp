// ground/train/trainer: a run stopped after update k and resumed from its checkpoint
// gives the same train.csv rows (wall-time columns aside) and the same parameters, bit
// for bit, as an uninterrupted run.
#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "ground/train/env_factory.hpp"
#include "ground/train/serial.hpp"
#include "ground/train/trainer.hpp"
#include "common/error.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
using test::rows_without_timing;
using test::tmpdir;

// eval.csv rows without the wall_s column (the 4th).
std::vector<std::string> eval_rows(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::size_t a = 0;
    for (int k = 0; k < 3; ++k) a = line.find(',', a) + 1;
    rows.push_back(line.substr(0, a) + line.substr(line.find(',', a) + 1));
  }
  return rows;
}

// shipped: the recipe of configs/train_image_*.toml in image mode on the rendered camera:
// the operating envelope (sun grid, gain, noise, boresight, altimeter bias), the noisy
// altimeter, standardised frames, the failure-aware teacher, the failure head and the
// oversampled vertical failures, on top of `privileged`.
// The shipped recipe's world and training switches; its factory built once (terrain and
// two radiance maps), so that the resumed trainer gets the same world.
FactoryMaker set_shipped_recipe(Config& world, TrainConfig& tc, Mode mode) {
  EnvelopeParams& e = world.envelope;
  e.sun_elevation_below_deg = 10.0;
  e.sun_elevation_above_deg = 10.0;
  e.sun_elevation_steps = 2;
  e.sun_azimuth_steps = 1;
  e.gain_spread = 0.2;
  e.noise_sigma_max = 0.02;
  e.boresight_sigma_deg = 0.05;
  e.boresight_jitter_deg = 0.01;
  e.altimeter_bias_frac_sigma = 0.003;
  world.altimeter.alt_sigma_m = 1.0;
  world.altimeter.alt_sigma_frac = 0.002;
  tc.frame_norm = "standardise";
  tc.aux_failure = true;
  tc.hard_failure_share = 0.5;
  const EnvironmentFactory rendered = training_environment_factory(world, mode);
  return [rendered](const Config&) { return rendered; };
}

// Teacher share, imitation noise, aux head, asymmetric critic, shards.
void set_privileged(TrainConfig& tc, bool shipped) {
  tc.teacher = shipped ? "adaptive-informed" : "zemzev";
  tc.imitation_updates = 2;
  tc.teacher_share_halflife = 1.0;
  tc.imitation_anneal_updates = 2;
  tc.imitation_noise = 0.05;
  tc.aux_coef = 0.5;
  tc.critic = "privileged";
  tc.ppo.shards = 2;
}

// Runs a (3 updates straight) and b (2 updates, then resumed to 3) have the same logs,
// candidates and final checkpoint, bit for bit.
void expect_same_runs(const std::string& a, const std::string& b) {
  const auto ra = rows_without_timing(a + "/train.csv");
  const auto rb = rows_without_timing(b + "/train.csv");
  ASSERT_EQ(ra.size(), 4u);
  EXPECT_EQ(ra, rb);
  const auto ea = eval_rows(a + "/eval.csv");
  ASSERT_EQ(ea.size(), 4u);  // header + one evaluation per update
  EXPECT_EQ(ea, eval_rows(b + "/eval.csv"));
  EXPECT_TRUE(std::filesystem::exists(a + "/best.bin"));
  EXPECT_TRUE(std::filesystem::exists(b + "/best.bin"));
  const std::vector<std::int64_t> kept = candidate_updates(a);
  EXPECT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept, candidate_updates(b));
  for (const std::int64_t u : kept) {
    const Checkpoint x = read_checkpoint(a + "/" + candidate_name(u)), y = read_checkpoint(b + "/" + candidate_name(u));
    EXPECT_EQ(x.updates, u);
    EXPECT_EQ(x.params, y.params) << u;
  }
  const Checkpoint ca = read_checkpoint(a + "/checkpoint.bin");
  const Checkpoint cb = read_checkpoint(b + "/checkpoint.bin");
  ASSERT_EQ(ca.params.size(), cb.params.size());
  for (std::size_t i = 0; i < ca.params.size(); ++i) ASSERT_EQ(ca.params[i], cb.params[i]) << i;
  EXPECT_EQ(ca.adam_m, cb.adam_m);
  EXPECT_EQ(ca.adam_v, cb.adam_v);
  EXPECT_EQ(ca.adam_steps, cb.adam_steps);
  EXPECT_EQ(ca.clip, cb.clip);
  EXPECT_EQ(ca.critic_stats, cb.critic_stats);
  EXPECT_EQ(ca.state_stats, cb.state_stats);
  EXPECT_EQ(ca.vec_stats, cb.vec_stats);
  EXPECT_EQ(ca.env_steps, cb.env_steps);
  EXPECT_GT(ca.adam_steps, 0);
}

void check_resume(Mode mode, bool privileged = false, bool shipped = false) {
  Config world = test::tiny_world(3.0);
  TrainConfig tc = test::tiny_train(mode);
  FactoryMaker make = [](const Config& c) { return flat_environment_factory(c); };
  if (shipped) make = set_shipped_recipe(world, tc, mode);
  if (privileged) set_privileged(tc, shipped);
  // The learning-rate schedule and the periodic evaluation must survive a resume too.
  tc.lr_final = 2e-4;
  tc.lr_decay_updates = 2;
  tc.eval_every = 1;
  tc.eval_episodes = 2;
  tc.keep_candidates = 2;  // of 3 evaluations: one is pushed out, across the resume in b
  const std::string tag = std::string(mode_name(mode)) + (privileged ? "_priv" : "") + (shipped ? "_shipped" : "");
  const std::string a = tmpdir("a_" + tag);
  const std::string b = tmpdir("b_" + tag);
  {
    Trainer t(world, tc, 42, a, make(world));
    std::vector<std::int64_t> seen;
    t.run(Budget{3, -1.0}, [&](const UpdateRow& r) { seen.push_back(r.update); });
    EXPECT_EQ(seen, (std::vector<std::int64_t>{1, 2, 3}));
  }
  {
    Trainer t(world, tc, 42, b, make(world));
    t.run(Budget{2, -1.0});
  }
  {
    // Resumed in a fresh trainer (as after a kill), with another worker count.
    auto t = Trainer::resume(b, make, 2);
    EXPECT_EQ(t->updates(), 2);
    t->run(Budget{3, -1.0});
    EXPECT_EQ(t->updates(), 3);
  }
  expect_same_runs(a, b);
}
}  // namespace

TEST(TrainerResume, StateModeIsBitIdentical) { check_resume(Mode::kState); }
TEST(TrainerResume, ImageModeIsBitIdentical) { check_resume(Mode::kImage); }
// The privileged-training schedule crosses from imitation to PPO across the resume.
TEST(TrainerResume, PrivilegedTrainingIsBitIdentical) { check_resume(Mode::kState, true); }
// The shipped recipe: image mode on rendered frames across the envelope, taught by the
// failure-aware guidance, with every privileged aid.
TEST(TrainerResume, ShippedRecipeOnTheCameraIsBitIdentical) { check_resume(Mode::kImage, true, true); }

TEST(TrainConfigSchedule, LearningRateDecaysLinearlyThenHolds) {
  TrainConfig tc;
  tc.ppo.lr = 1e-3;
  EXPECT_EQ(learning_rate(tc, 0), 1e-3);
  EXPECT_EQ(learning_rate(tc, 1000000), 1e-3);  // constant by default
  tc.lr_final = 1e-4;
  tc.lr_decay_updates = 10;
  EXPECT_EQ(learning_rate(tc, 0), 1e-3);
  EXPECT_NEAR(learning_rate(tc, 5), 5.5e-4, 1e-15);
  EXPECT_NEAR(learning_rate(tc, 10), 1e-4, 1e-15);
  EXPECT_NEAR(learning_rate(tc, 50), 1e-4, 1e-15);
}

TEST(TrainerEval, BestCheckpointIsTheLowestScore) {
  const Config world = test::tiny_world(2.0);
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.eval_every = 1;
  tc.eval_episodes = 2;
  const std::string d = tmpdir("eval_best");
  Trainer t(world, tc, 3, d, flat_environment_factory(world));
  std::vector<EvalRow> evals;
  t.run(Budget{4, -1.0}, {}, [&](const EvalRow& e) { evals.push_back(e); });
  ASSERT_EQ(evals.size(), 4u);
  double best = 1e300;
  std::int64_t best_update = -1;
  for (const EvalRow& e : evals) {
    EXPECT_NEAR(e.score, e.pos_mean + e.vel_mean + kMissedLandingScore * (1.0 - e.success), 1e-9);
    EXPECT_EQ(e.best, e.score < best);
    if (e.score < best) {
      best = e.score;
      best_update = e.update;
    }
  }
  EXPECT_EQ(read_checkpoint(d + "/best.bin").updates, best_update);
  // evaluate() flies the policy mean: the same policy gives the same row.
  const EvalRow again = t.evaluate();
  EXPECT_EQ(again.score, evals.back().score);
}

TEST(TrainerResume, DropsRowsPastTheCheckpoint) {
  const Config world = test::tiny_world(2.0);
  const std::string d = tmpdir("rows");
  {
    Trainer t(world, test::tiny_train(Mode::kState), 1, d, flat_environment_factory(world));
    t.run(Budget{1, -1.0});
  }
  {  // a row of an update whose checkpoint never landed
    std::ofstream out(d + "/train.csv", std::ios::app);
    out << "2,garbage\n";
  }
  auto t = Trainer::resume(d, [](const Config& c) { return flat_environment_factory(c); });
  EXPECT_EQ(rows_without_timing(d + "/train.csv").size(), 2u);
}

TEST(Checkpoint, RejectsForeignAndTruncatedFiles) {
  EXPECT_THROW((void)parse_checkpoint("hello world, not a checkpoint", "x.bin"), InputError);
  const Config world = test::tiny_world(1.0);
  const std::string d = tmpdir("trunc");
  Trainer t(world, test::tiny_train(Mode::kState), 1, d, flat_environment_factory(world));
  const std::string bytes = serialise_checkpoint(t.checkpoint());
  EXPECT_NO_THROW((void)parse_checkpoint(bytes, "ok"));
  EXPECT_THROW((void)parse_checkpoint(bytes.substr(0, bytes.size() - 3), "cut.bin"), InputError);
}

TEST(TrainerBudget, WallTimeBudgetStopsTheSession) {
  const Config world = test::tiny_world(1.0);
  const std::string d = tmpdir("minutes");
  Trainer t(world, test::tiny_train(Mode::kState), 1, d, flat_environment_factory(world));
  t.run(Budget{-1, 0.0});
  EXPECT_EQ(t.updates(), 0);
  t.run(Budget{2, 10.0});
  EXPECT_EQ(t.updates(), 2);
}

TEST(Checkpoint, OtherModesStatisticsOfAnotherWidthArePassedOver) {
  const TrainConfig tc = test::tiny_train(Mode::kImage);
  Agent a(tc, 7);
  Checkpoint ck;
  capture(a, ck);
  ck.state_stats = {0.0, 1.0, 2.0};  // an older, narrower state input: unused in image mode
  Agent b(tc, 7);
  EXPECT_NO_THROW(restore(ck, b, "old.bin"));
  ck.vec_stats = {0.0, 1.0, 2.0};  // but the image mode's own statistics must fit
  EXPECT_THROW(restore(ck, b, "bad.bin"), InputError);
}

// A kill after train.csv got the row of update 2 and before checkpoint.bin did (the log is
// written first): resume drops the row past the checkpoint and the repeated update writes
// it again, so the log ends with every row, equal to an uninterrupted run's.
TEST(TrainerResume, AKillBetweenLogAndCheckpointLosesNoRow) {
  const Config world = test::tiny_world(2.0);
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.eval_every = 1;
  tc.eval_episodes = 2;
  const std::string ref = tmpdir("kill_ref");
  const std::string d = tmpdir("kill");
  {
    Trainer t(world, tc, 1, ref, flat_environment_factory(world));
    t.run(Budget{3, -1.0});
  }
  std::string ck1;
  {
    Trainer t(world, tc, 1, d, flat_environment_factory(world));
    t.run(Budget{1, -1.0});
    std::ifstream in(d + "/checkpoint.bin", std::ios::binary);
    ck1.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    t.run(Budget{2, -1.0});
  }
  {  // the state of a kill before the rename of update 2's checkpoint
    std::ofstream out(d + "/checkpoint.bin", std::ios::binary | std::ios::trunc);
    out << ck1;
  }
  auto t = Trainer::resume(d, [](const Config& c) { return flat_environment_factory(c); });
  EXPECT_EQ(t->updates(), 1);
  t->run(Budget{3, -1.0});
  EXPECT_EQ(rows_without_timing(d + "/train.csv"), rows_without_timing(ref + "/train.csv"));
  EXPECT_EQ(eval_rows(d + "/eval.csv"), eval_rows(ref + "/eval.csv"));
  EXPECT_EQ(rows_without_timing(d + "/train.csv").size(), 4u);  // header + 3
}

TEST(TrainerResume, ALogMissingARowOfACheckpointedUpdateIsRefused) {
  const Config world = test::tiny_world(2.0);
  const std::string d = tmpdir("missing_row");
  {
    Trainer t(world, test::tiny_train(Mode::kState), 1, d, flat_environment_factory(world));
    t.run(Budget{3, -1.0});
  }
  std::ifstream in(d + "/train.csv");
  std::string header, r1, r2, r3;
  std::getline(in, header), std::getline(in, r1), std::getline(in, r2), std::getline(in, r3);
  in.close();
  std::ofstream(d + "/train.csv", std::ios::trunc) << header << "\n" << r1 << "\n" << r3 << "\n";
  try {
    (void)Trainer::resume(d, [](const Config& c) { return flat_environment_factory(c); });
    FAIL() << "resume accepted a log without the row of update 2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row of update 2 is missing"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, ChecksumFinitenessAndHugeCountsAreCheckedOnLoad) {
  const Config world = test::tiny_world(1.0);
  const std::string d = tmpdir("sum");
  Trainer t(world, test::tiny_train(Mode::kState), 1, d, flat_environment_factory(world));
  Checkpoint ck = t.checkpoint();
  const std::string bytes = serialise_checkpoint(ck);
  ASSERT_EQ(bytes.compare(bytes.size() - 16, 8, "PPCKSUM1"), 0);
  auto error = [](const std::string& b) -> std::string {
    try {
      (void)parse_checkpoint(b, "c.bin");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // Every single flipped byte is refused (payload, checksum trailer, its tag).
  for (std::size_t pos : {std::size_t{40}, bytes.size() / 2, bytes.size() - 20, bytes.size() - 12, bytes.size() - 1}) {
    std::string b = bytes;
    b[pos] = static_cast<char>(b[pos] ^ 0x04);
    EXPECT_NE(error(b), "") << "a flipped byte at " << pos << " was accepted";
  }
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x04);
  EXPECT_NE(error(flipped).find("checksum mismatch"), std::string::npos) << error(flipped);
  // A NaN parameter with a valid checksum: refused as non-finite.
  ck.params[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error(serialise_checkpoint(ck)).find("parameter 3 of"), std::string::npos)
      << error(serialise_checkpoint(ck));
  ck = t.checkpoint();
  ck.critic_stats[1] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error(serialise_checkpoint(ck)).find("infinite"), std::string::npos);
  // A count near 2^64 / 4 (the byte count wraps): a clear truncation error, no bad_alloc.
  ByteWriter w;
  w.str("PINPOINT-TRAIN-CHECKPOINT");
  w.u64(kCheckpointVersion);
  w.str("state"), w.str(""), w.str("");
  w.u64(1), w.i64(0), w.i64(0), w.i64(0), w.f64(0.0), w.u64(0);
  w.u64(std::uint64_t{1} << 62);  // params count
  // Without a trailer: refused (cut off or written before checksums) unless asked for.
  EXPECT_NE(error(w.bytes()).find("without a checksum trailer"), std::string::npos) << error(w.bytes());
  EXPECT_NE(error(bytes.substr(0, bytes.size() - 16)).find("PINPOINT_UNVERIFIED_CHECKPOINTS=1"), std::string::npos);
  ::setenv("PINPOINT_UNVERIFIED_CHECKPOINTS", "1", 1);
  EXPECT_NE(error(w.bytes()).find("truncated at byte"), std::string::npos) << error(w.bytes());
  EXPECT_NO_THROW((void)parse_checkpoint(bytes.substr(0, bytes.size() - 16), "old.bin"));
  ::unsetenv("PINPOINT_UNVERIFIED_CHECKPOINTS");
}

// A policy that hovers above the target until the time limit (small errors, no landing)
// must not rank above one that lands most episodes (seen in an image-mode run).
TEST(TrainerEval, ScoreRanksLandingsAboveSmallErrorsWithoutLanding) {
  EXPECT_LT(eval_score(3.88, 1.09, 0.90), eval_score(2.33, 1.00, 0.0));
  EXPECT_LT(eval_score(1.0, 0.5, 1.0), eval_score(3.0, 0.5, 1.0));  // among full successes: the errors
  EXPECT_EQ(eval_score(4.0, 2.0, 1.0), 6.0);
}

// A checkpoint teacher is recorded by its checksum; a resume refuses a replaced file.
TEST(TrainerResume, AReplacedTeacherCheckpointIsRefused) {
  const Config world = test::tiny_world(3.0);
  const std::string dir = tmpdir("teacher_src");
  {
    Trainer t(world, test::tiny_train(Mode::kState), 1, dir, flat_environment_factory(world));
    t.run(Budget{1, -1.0});
  }
  const std::string teacher = dir + "/teacher.bin";
  std::filesystem::copy_file(dir + "/checkpoint.bin", teacher, std::filesystem::copy_options::overwrite_existing);
  TrainConfig tc = test::tiny_train(Mode::kState);
  tc.teacher = teacher;
  tc.imitation_updates = 2;
  const std::string run = tmpdir("teacher_run");
  {
    Trainer t(world, tc, 2, run, flat_environment_factory(world));
    t.run(Budget{1, -1.0});
  }
  const Checkpoint ck = read_checkpoint(run + "/checkpoint.bin");
  EXPECT_NE(ck.train_toml.find("teacher_checksum = \""), std::string::npos);
  EXPECT_EQ(ck.train_toml.find("teacher_checksum = \"\""), std::string::npos) << "not recorded";
  // The same file resumes; another checkpoint under its name is refused.
  EXPECT_NO_THROW((void)Trainer::resume(
      run, [](const Config& c) { return flat_environment_factory(c); }, 1));
  {
    const std::string other = tmpdir("teacher_other");
    Trainer t(world, test::tiny_train(Mode::kState), 7, other, flat_environment_factory(world));
    t.run(Budget{1, -1.0});
    std::filesystem::copy_file(other + "/checkpoint.bin", teacher, std::filesystem::copy_options::overwrite_existing);
  }
  try {
    (void)Trainer::resume(
        run, [](const Config& c) { return flat_environment_factory(c); }, 1);
    FAIL() << "a replaced teacher was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the teacher checkpoint changed since the run started"), std::string::npos)
        << e.what();
  }
}

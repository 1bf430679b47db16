// app/checkpoint_selection: a run's candidates flown on validation episodes; the rows are
// those of pinpoint eval on the same scenarios (the same bits), and the pick is the lowest
// total score.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/checkpoint_selection.hpp"
#include "app/guidance_setup.hpp"
#include "common/error.hpp"
#include "ground/train/env_factory.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
namespace fs = std::filesystem;

namespace {
// A small world (8 m posts, short episodes): seconds to build and to fly.
Config small_world() {
  Config c = train::test::tiny_world(4.0);
  c.terrain.post_m = 8.0;
  c.terrain.margin_m = 300.0;
  return c;
}

// Two image-mode checkpoints of one tiny run: after update 1 (a candidate) and update 2.
std::string tiny_run(const Config& world) {
  const std::string dir = train::test::tmpdir("selection_run");
  train::TrainConfig tc = train::test::tiny_train(train::Mode::kImage);
  tc.eval_every = 1;
  tc.eval_episodes = 2;
  tc.keep_candidates = 1;
  train::Trainer t(world, tc, 7, dir, train::flat_environment_factory(world));
  t.run(train::Budget{2, -1.0});
  return dir;
}
}  // namespace

TEST(CheckpointSelection, RowsAreEvalsOnTheSameScenariosAndThePickIsTheLowestTotal) {
  const Config world = small_world();
  const std::string dir = tiny_run(world);
  // keep_candidates = 1: the one candidate is best.bin's update, and best.bin is left out.
  std::vector<std::string> files = run_candidates(dir);
  ASSERT_EQ(files.size(), 2u) << files.size();
  EXPECT_EQ(fs::path(files[1]).filename(), "checkpoint.bin");
  ASSERT_NE(fs::path(files[0]).filename(), "checkpoint.bin");
  fs::remove(files[0]);  // without it, best.bin is a candidate of its own
  files = run_candidates(dir);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(fs::path(files[0]).filename(), "best.bin");
  // A third, distinct file: update 1's checkpoint as a candidate.
  train::Checkpoint ck = train::read_checkpoint(files[1]);
  ck.params[0] += 0.25;
  train::write_checkpoint(dir + "/" + train::candidate_name(1), ck);
  files = run_candidates(dir);
  ASSERT_EQ(files.size(), 3u);

  Config other = world;
  other.camera.sun_elevation_deg = 20.0;
  SelectionOptions o;
  o.episodes = 3;
  o.seed = 5;
  o.threads = 1;
  WorldCache cache;
  const Selection s = select_checkpoint(files, {{"a", world}, {"b", other}}, o, cache);
  ASSERT_EQ(s.rows.size(), 9u);  // 3 files x (2 worlds + all)
  std::size_t argmin = 0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    EXPECT_EQ(s.rows[3 * f + 2].world, "all");
    EXPECT_EQ(s.rows[3 * f + 2].summary.episodes, 6u);
    if (s.rows[3 * f + 2].score < s.rows[3 * argmin + 2].score) argmin = f;
  }
  EXPECT_EQ(s.pick, argmin);

  // The last checkpoint on world b: what pinpoint eval flies on those scenarios.
  const std::vector<Scenario> sc = sample_scenarios(other, 5, 3);
  const GuidanceSetup g = guidance_setup("policy", other, "float", files[2], cache);
  BatchOptions bo;
  bo.threads = 1;
  const Summary direct = summarize(run_batch(sc, 5, environment_factory(cache.world(other)), g.make, bo));
  const Summary& via = s.rows[7].summary;
  EXPECT_EQ(via.episodes, direct.episodes);
  EXPECT_EQ(via.pos_err_m.mean, direct.pos_err_m.mean);
  EXPECT_EQ(via.vel_err_mps.mean, direct.vel_err_mps.mean);
  EXPECT_EQ(via.fuel_kg.mean, direct.fuel_kg.mean);
  EXPECT_EQ(via.success_rate, direct.success_rate);

  const std::string csv = selection_csv(s);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10);  // header + 9 rows
  EXPECT_NE(csv.find(files[s.pick] + ",all,6,"), std::string::npos);
}

TEST(CheckpointSelection, AFolderWithoutARunIsRefusedByName) {
  const std::string dir = train::test::tmpdir("selection_empty");
  fs::create_directories(dir);
  try {
    run_candidates(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
}

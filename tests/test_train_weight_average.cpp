// ground/train/weight_average: the mean of one run's checkpoints, and the refusal of
// checkpoints that are not of one run or whose input normalisations are too far apart.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/rng.hpp"
#include "ground/train/agent.hpp"
#include "ground/train/weight_average.hpp"
#include "sim/config.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
// An image-mode checkpoint of a fresh agent (weights drawn from `init_seed`) whose input
// statistics have seen `frames` seeded random batches of frames and altimeter samples
// (drawn from `data_seed`): the same data seed gives the same statistics.
Checkpoint run_checkpoint(std::uint64_t init_seed, std::uint64_t data_seed, int frames, std::int64_t updates) {
  TrainConfig tc = test::tiny_train(Mode::kImage);
  Agent agent(tc, init_seed);
  Rng rng(data_seed);
  for (int f = 0; f < frames; ++f) test::feed_random_statistics(agent, rng);
  Checkpoint ck;
  ck.mode = "image";
  ck.config_toml = to_toml(test::tiny_world());
  ck.train_toml = train_config_toml(tc);
  ck.seed = 7;  // the run's seed (the agents' initial weights differ by init_seed)
  ck.updates = updates;
  ck.warmed_up = true;
  capture(agent, ck);
  ck.readout = {1.0f, 2.0f};
  return ck;
}
}  // namespace

TEST(WeightAverage, TheMeanOfTheParametersWithTheLatestCheckpointsOtherFields) {
  const std::vector<Checkpoint> cks = {run_checkpoint(1, 5, 3, 1500), run_checkpoint(2, 5, 3, 1750),
                                       run_checkpoint(3, 5, 3, 1600)};
  const WeightAverage m = average_checkpoints(cks, {"a", "b", "c"});
  ASSERT_EQ(m.checkpoint.params.size(), cks[0].params.size());
  for (std::size_t k = 0; k < cks[0].params.size(); k += 97) {
    const double mean = (static_cast<double>(cks[0].params[k]) + cks[1].params[k] + cks[2].params[k]) / 3.0;
    EXPECT_EQ(m.checkpoint.params[k], static_cast<float>(mean)) << k;
  }
  EXPECT_EQ(m.checkpoint.updates, 1750);
  EXPECT_EQ(m.checkpoint.image_stats, cks[1].image_stats);
  EXPECT_TRUE(m.checkpoint.readout.empty());  // fitted to another policy: dropped
  EXPECT_EQ(m.normalisation_shift, 0.0);
  EXPECT_EQ(average_checkpoints({cks[0]}, {"a"}).checkpoint.params, cks[0].params);
}

TEST(WeightAverage, CheckpointsOfAnotherRunAreRefusedNamingTheField) {
  const Checkpoint a = run_checkpoint(1, 5, 3, 1500);
  Checkpoint b = run_checkpoint(2, 5, 3, 1600);
  b.seed = 8;
  try {
    average_checkpoints({a, b}, {"a.bin", "b.bin"});
    FAIL() << "averaged checkpoints of two runs";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.bin: not of the same run as a.bin: its seed (8, not 7)"), std::string::npos)
        << e.what();
  }
  Checkpoint d = run_checkpoint(2, 5, 3, 1600);
  d.params.pop_back();
  EXPECT_THROW(average_checkpoints({a, d}, {"a", "d"}), InputError);
  EXPECT_THROW(average_checkpoints({}, {}), InputError);
}

TEST(WeightAverage, InputNormalisationsFarApartAreRefusedCloseOnesMeasured) {
  // Statistics of other data (another seed, 3 batches): offsets and scales several % apart.
  const Checkpoint a = run_checkpoint(1, 5, 3, 1500), far = run_checkpoint(2, 6, 3, 1600);
  try {
    average_checkpoints({a, far}, {"a.bin", "far.bin"});
    FAIL() << "averaged checkpoints with far-apart input normalisations";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a.bin: its input normalisation is"), std::string::npos) << e.what();
  }
  // The same data and then a little more (200 batches against 201): a small shift, measured.
  const Checkpoint early = run_checkpoint(1, 5, 200, 1500), late = run_checkpoint(2, 5, 201, 1600);
  const WeightAverage m = average_checkpoints({early, late}, {"early", "late"});
  EXPECT_GT(m.normalisation_shift, 0.0);
  EXPECT_LE(m.normalisation_shift, kMaxNormalisationShift);
}

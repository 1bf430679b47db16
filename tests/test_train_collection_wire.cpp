// ground/train/collection_wire and the Trainer over processes (threads standing in for
// MPI ranks): a rollout collected in rank shares and joined is the one-process rollout bit
// for bit, and a training run over 2 ranks gives the parameters and train.csv rows of one
// process with the same update_shards.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.hpp"
#include "ground/train/collection_wire.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/trainer.hpp"
#include "thread_processes.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
// Everything of a collection but the two measured times at the end of its bytes.
std::string bits(const Collection& c) {
  const std::string b = pack_collection(c);
  return b.substr(0, b.size() - 2 * sizeof(double));
}

// The summed aux bands (step counts and squared errors per bin) by their bits.
std::string aux_bits(const AuxBands& a) { return std::string(reinterpret_cast<const char*>(&a), sizeof a); }

using train::test::rows_without_timing;
using train::test::tmpdir;

TrainConfig privileged_tiny() {
  TrainConfig tc = train::test::tiny_train(Mode::kState);
  tc.aux_coef = 0.1;  // aux targets and bands travel too
  tc.teacher = "zemzev";
  return tc;
}
}  // namespace

TEST(CollectionWire, RoundTripKeepsEveryBit) {
  const Config world = train::test::tiny_world(2.0);
  const TrainConfig tc = privileged_tiny();
  Agent agent(tc, 4);
  Collector col(world, flat_environment_factory(world), Mode::kState, 1);
  col.set_teacher(Trainer::make_teacher(tc, world));
  CollectOptions opt;
  opt.imitation = true;
  opt.teacher_share = 0.5;
  const Collection a = col.collect(agent, 9, 1, 0, 3, opt);
  Collection b(col.pixels(), agent.critic_inputs());
  unpack_collection(pack_collection(a), b);
  for (const AuxBands& x : b.aux_episodes) b.aux.add(x);
  EXPECT_EQ(pack_collection(b), pack_collection(a));
  EXPECT_EQ(aux_bits(b.aux), aux_bits(a.aux));
  EXPECT_GT(a.aux_episodes.size(), 0u);
  EXPECT_EQ(b.teacher_episodes, a.teacher_episodes);
  EXPECT_THROW(unpack_collection(pack_collection(a) + "x", b), std::exception);
}

TEST(CollectionWire, SharesJoinedInRankOrderAreTheOneProcessRollout) {
  const Config world = train::test::tiny_world(2.0);
  const TrainConfig tc = privileged_tiny();
  Agent agent(tc, 4);
  CollectOptions opt;
  opt.imitation = true;
  opt.teacher_share = 0.5;
  auto collect_on = [&](Processes& p) {
    Collector col(world, flat_environment_factory(world), Mode::kState, 1);
    col.set_teacher(Trainer::make_teacher(tc, world));
    return collect_shared(p, col, agent, 9, 1, 4, 5, opt);
  };
  SingleProcess alone;
  const Collection one = collect_on(alone);
  ASSERT_EQ(one.episodes.size(), 5u);
  for (const int ranks : {2, 3}) {
    std::vector<std::string> got(static_cast<std::size_t>(ranks));
    std::vector<std::string> aux(static_cast<std::size_t>(ranks));
    pinpoint::test::run_ranks(ranks, [&](Processes& p) {
      const Collection c = collect_on(p);
      got[static_cast<std::size_t>(p.rank())] = bits(c);
      aux[static_cast<std::size_t>(p.rank())] = aux_bits(c.aux);
    });
    for (int r = 0; r < ranks; ++r) {
      EXPECT_EQ(got[static_cast<std::size_t>(r)], bits(one)) << "rank " << r << " of " << ranks;
      EXPECT_EQ(aux[static_cast<std::size_t>(r)], aux_bits(one.aux));
    }
  }
}

TEST(CollectionWire, TrainerOverTwoRanksMatchesOneProcessWithTheSameShards) {
  const Config world = train::test::tiny_world(2.0);
  TrainConfig tc = train::test::tiny_train(Mode::kState);
  tc.ppo.shards = 2;
  tc.eval_every = 1;
  tc.eval_episodes = 3;
  const std::string a = tmpdir("wire_one"), b = tmpdir("wire_two");
  std::vector<float> one_params;
  {
    Trainer t(world, tc, 5, a, flat_environment_factory(world));
    t.run(Budget{2, -1.0});
    for (const auto& p : t.agent().params()) one_params.insert(one_params.end(), p.value, p.value + p.size);
  }
  std::vector<std::vector<float>> params(2);
  pinpoint::test::run_ranks(2, [&](Processes& p) {
    Trainer t(world, tc, 5, b, flat_environment_factory(world), &p);
    t.run(Budget{2, -1.0});
    for (const auto& v : t.agent().params())
      params[static_cast<std::size_t>(p.rank())].insert(params[static_cast<std::size_t>(p.rank())].end(), v.value,
                                                        v.value + v.size);
  });
  EXPECT_EQ(params[0], one_params);
  EXPECT_EQ(params[1], one_params);
  EXPECT_EQ(rows_without_timing(b + "/train.csv"), rows_without_timing(a + "/train.csv"));
  ASSERT_EQ(rows_without_timing(a + "/train.csv").size(), 3u);
  // eval.csv: its wall_s column differs; the score and the best flag do not.
  EXPECT_TRUE(std::filesystem::exists(b + "/best.bin"));
  // More processes than shards is refused, naming the key.
  tc.ppo.shards = 1;
  try {
    pinpoint::test::run_ranks(
        2, [&](Processes& p) { Trainer t(world, tc, 5, tmpdir("wire_refused"), flat_environment_factory(world), &p); });
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("update_shards = 1 with 2 processes"), std::string::npos) << e.what();
  }
}

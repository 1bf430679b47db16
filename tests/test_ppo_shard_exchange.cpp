// ground/ppo/shard_exchange: an update whose minibatch shards are computed by several
// processes (threads standing in for MPI ranks) takes, on every rank, the same steps bit
// for bit as one process with the same shard count.
#include <gtest/gtest.h>

#include <mutex>

#include "ppo_toy.hpp"
#include "thread_processes.hpp"

namespace pinpoint::ppo {
namespace {

using test::Toy;

struct Result {
  std::vector<float> params;
  UpdateDiagnostics diag;
};

// Two updates of the toy task with `shards` shards; processes may be null.
Result train_toy(int shards, int threads, Processes* processes) {
  Toy toy(6);
  PpoConfig c;
  c.epochs = 2;
  c.minibatches = 2;
  c.window = 7;
  c.entropy_coef = 0.01;
  c.shards = shards;
  c.threads = threads;
  PpoUpdater up(toy.policy, toy.head, toy.critic, c, 11);
  up.set_processes(processes);
  Result res;
  for (int u = 0; u < 2; ++u) {
    Rng rng(12 + static_cast<std::uint64_t>(u));
    RolloutStorage r(nn::PolicyNet<float>::kPixels, 5, nn::PolicyNet<float>::kHidden);
    toy.rollout(r, 5, 20, rng);
    res.diag = up.update(r);
  }
  for (const auto& p : up.params()) res.params.insert(res.params.end(), p.value, p.value + p.size);
  return res;
}

TEST(ShardExchange, RanksMatchOneProcessWithTheSameShards) {
  for (const int shards : {2, 3, 4}) {
    const Result one = train_toy(shards, 1, nullptr);
    for (const int ranks : {2, 3}) {
      if (ranks > shards) continue;
      std::vector<Result> got(static_cast<std::size_t>(ranks));
      pinpoint::test::run_ranks(
          ranks, [&](Processes& p) { got[static_cast<std::size_t>(p.rank())] = train_toy(shards, 1, &p); });
      for (const Result& r : got) {
        EXPECT_EQ(r.params, one.params) << shards << " shards over " << ranks << " ranks";
        EXPECT_EQ(r.diag.kl, one.diag.kl);
        EXPECT_EQ(r.diag.policy_loss, one.diag.policy_loss);
        EXPECT_EQ(r.diag.value_loss, one.diag.value_loss);
        EXPECT_EQ(r.diag.entropy, one.diag.entropy);
        EXPECT_EQ(r.diag.grad_norm, one.diag.grad_norm);
        EXPECT_EQ(r.diag.minibatch_steps, one.diag.minibatch_steps);
      }
    }
  }
}

TEST(ShardExchange, OwnershipIsTheRankShareOfTheShards) {
  SingleProcess alone;
  EXPECT_TRUE(owns_shard(nullptr, 3, 4));
  EXPECT_TRUE(owns_shard(&alone, 3, 4));
  pinpoint::test::run_ranks(2, [](Processes& p) {
    // 5 shards over 2 ranks: rank 0 has 0, 1; rank 1 has 2, 3, 4.
    for (std::size_t k = 0; k < 5; ++k) {
      if (owns_shard(&p, k, 5) != ((k >= 2) == (p.rank() == 1))) throw std::logic_error("wrong owner");
    }
  });
}

TEST(ShardExchange, FewerShardsThanProcessesIsRefused) {
  Toy toy(6);
  PpoConfig c;
  c.shards = 1;
  PpoUpdater up(toy.policy, toy.head, toy.critic, c, 11);
  pinpoint::test::ThreadGroup group(2);
  pinpoint::test::ThreadProcesses p(group, 0);
  EXPECT_THROW(up.set_processes(&p), std::invalid_argument);
}

}  // namespace
}  // namespace pinpoint::ppo

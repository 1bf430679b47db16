// ground/ppo/shard_exchange.hpp - the shards of a minibatch (ppo.hpp, update_shards) over
// the processes of a run (common/processes.hpp): process p computes the shards of its
// rank_share of 0 .. S-1, then exchange_shards() gives every process every shard's
// gradient and loss stats by their bits. The updater then adds them in shard order as it
// does on one process, so every rank takes the same Adam step and the result is that of
// one process with the same update_shards, whatever the number of processes (<= S).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/processes.hpp"
#include "common/wire_bytes.hpp"
#include "ground/nn/tensor.hpp"
#include "ground/ppo/ppo_loss.hpp"

namespace pinpoint::ppo {

// Where shard k's gradient (params' grad buffers) and loss stats live on this process.
struct ShardSlot {
  const nn::ParamList<float>* params;
  LossStats* stats;
};

// Whether this process computes shard k of `shards` (always, without processes).
inline bool owns_shard(const Processes* p, std::size_t k, std::size_t shards) {
  if (p == nullptr) return true;
  const auto [first, last] = rank_share(shards, p->rank(), p->size());
  return k >= first && k < last;
}

// Collective: every slot is filled with what its owner computed (own slots are kept).
inline void exchange_shards(Processes& p, const std::vector<ShardSlot>& slots) {
  static_assert(std::is_trivially_copyable<LossStats>::value, "LossStats goes by its bits");
  const std::size_t S = slots.size();
  std::string mine;
  WireWriter out{mine};
  const auto [first, last] = rank_share(S, p.rank(), p.size());
  for (std::size_t k = first; k < last; ++k) {
    out.pod(*slots[k].stats);
    for (const auto& v : *slots[k].params) out.bytes(v.grad, sizeof(float) * static_cast<std::size_t>(v.size));
  }
  const std::vector<std::string> all = p.all_gather(mine);
  for (int r = 0; r < p.size(); ++r) {
    if (r == p.rank()) continue;
    const auto [lo, hi] = rank_share(S, r, p.size());
    WireReader in(all[static_cast<std::size_t>(r)],
                  "exchange_shards: rank " + std::to_string(r) + " sent too few bytes");
    for (std::size_t k = lo; k < hi; ++k) {
      in.pod(*slots[k].stats);
      for (const auto& v : *slots[k].params) in.bytes(v.grad, sizeof(float) * static_cast<std::size_t>(v.size));
    }
    if (!in.at_end())
      throw std::runtime_error("exchange_shards: rank " + std::to_string(r) + " sent a different shape");
  }
}

}  // namespace pinpoint::ppo

#include "ground/train/collection_wire.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "ground/train/serial.hpp"
#include "sim/record_wire.hpp"

namespace pinpoint::train {

namespace {
constexpr const char* kSource = "rollout bytes from another rank";

void floats(ByteWriter& w, const float* p, long n) { w.f32s(p, static_cast<std::size_t>(n)); }
void cat(std::vector<float>& a, const std::vector<float>& b) { a.insert(a.end(), b.begin(), b.end()); }
}  // namespace

std::string pack_collection(const Collection& c) {
  const ppo::RolloutStorage& s = c.storage;
  ByteWriter w;
  const long n = s.steps();
  w.u64(static_cast<std::uint64_t>(s.episodes()));
  for (int e = 0; e < s.episodes(); ++e) {
    w.i64(s.episode_length(e));
    w.u64(s.episode_terminated(e) ? 1 : 0);
    const float boot = s.episode_bootstrap(e);
    floats(w, &boot, 1);
  }
  // Per-step arrays, whole (the storage keeps each contiguous in step order).
  floats(w, s.image(0), n * s.pixels());
  floats(w, s.vec(0), n * pinpoint::flight::kVectorInputs);
  floats(w, s.critic(0), n * s.critic_inputs());
  floats(w, s.h_prev(0), n * s.hidden());
  floats(w, s.action(0), n * 3);
  floats(w, s.teacher(0), n * 3);
  floats(w, s.aux_target(0), n * ppo::kAuxTargets);
  std::vector<float> logp(static_cast<std::size_t>(n)), value(logp), r_shape(logp), r_term(logp);
  for (long t = 0; t < n; ++t) {
    logp[static_cast<std::size_t>(t)] = s.logp(t);
    value[static_cast<std::size_t>(t)] = s.value(t);
    r_shape[static_cast<std::size_t>(t)] = s.reward_shaping(t);
    r_term[static_cast<std::size_t>(t)] = s.reward_terminal(t);
  }
  for (const auto* v : {&logp, &value, &r_shape, &r_term}) w.f32s(v->data(), v->size());

  std::vector<EpisodeRecord> records;
  w.u64(c.episodes.size());
  for (const EpisodeOutcome& o : c.episodes) {
    records.push_back(o.record);
    w.u64(o.out_of_terrain ? 1 : 0);
  }
  w.str(pack_records(records));
  for (const auto* v : {&c.raw_pixels, &c.raw_vec, &c.raw_state, &c.raw_critic}) w.f32s(v->data(), v->size());
  w.u64(c.aux_episodes.size());
  for (const AuxBands& a : c.aux_episodes) {
    w.f64s(a.n, kAuxBins);
    w.f64s(a.pos_sq, kAuxBins);
    w.f64s(a.vel_sq, kAuxBins);
  }
  w.i64(c.teacher_episodes);
  w.f64(c.timing.render_s);
  w.f64(c.timing.inference_s);
  return w.bytes();
}

void unpack_collection(const std::string& bytes, Collection& out) {
  ByteReader r(bytes, kSource);
  ppo::RolloutStorage& s = out.storage;
  const std::uint64_t episodes = r.u64();
  std::vector<std::int64_t> len;
  std::vector<bool> terminated;
  std::vector<float> boot;
  for (std::uint64_t e = 0; e < episodes; ++e) {
    len.push_back(r.i64());
    terminated.push_back(r.u64() != 0);
    boot.push_back(r.f32s().at(0));
  }
  const std::vector<float> image = r.f32s(), vec = r.f32s(), critic = r.f32s(), h = r.f32s(), action = r.f32s(),
                           teacher = r.f32s(), aux = r.f32s(), logp = r.f32s(), value = r.f32s(), r_shape = r.f32s(),
                           r_term = r.f32s();
  const std::size_t P = static_cast<std::size_t>(s.pixels()), C = static_cast<std::size_t>(s.critic_inputs()),
                    H = static_cast<std::size_t>(s.hidden()), n = logp.size();
  if (image.size() != n * P || critic.size() != n * C || h.size() != n * H || aux.size() != n * ppo::kAuxTargets) {
    throw std::runtime_error(std::string(kSource) + ": a storage of another shape");
  }
  std::size_t t = 0;
  for (std::uint64_t e = 0; e < episodes; ++e) {
    s.begin_episode();
    for (std::int64_t k = 0; k < len[e]; ++k, ++t) {
      s.add_step({image.data() + t * P, vec.data() + pinpoint::flight::kVectorInputs * t, critic.data() + t * C,
                  h.data() + t * H, action.data() + 3 * t, logp[t], value[t], r_shape[t], r_term[t],
                  teacher.data() + 3 * t, aux.data() + t * ppo::kAuxTargets});
    }
    s.end_episode(terminated[e], boot[e]);
  }
  std::vector<bool> off_terrain(r.u64());
  for (std::size_t k = 0; k < off_terrain.size(); ++k) off_terrain[k] = r.u64() != 0;
  std::vector<EpisodeRecord> records;
  unpack_records(r.str(), records);
  if (records.size() != off_terrain.size()) throw std::runtime_error(std::string(kSource) + ": episode count mismatch");
  for (std::size_t k = 0; k < records.size(); ++k) out.episodes.push_back({records[k], off_terrain[k]});
  for (auto* v : {&out.raw_pixels, &out.raw_vec, &out.raw_state, &out.raw_critic}) cat(*v, r.f32s());
  const std::uint64_t aux_episodes = r.u64();
  for (std::uint64_t e = 0; e < aux_episodes; ++e) {
    AuxBands a;
    for (double* dst : {a.n, a.pos_sq, a.vel_sq}) {
      const std::vector<double> v = r.f64s();
      if (v.size() != static_cast<std::size_t>(kAuxBins)) throw std::runtime_error(std::string(kSource) + ": aux bins");
      std::copy(v.begin(), v.end(), dst);
    }
    out.aux_episodes.push_back(a);
  }
  out.teacher_episodes += static_cast<int>(r.i64());
  out.timing.render_s += r.f64();
  out.timing.inference_s += r.f64();
  if (!r.at_end()) throw std::runtime_error(std::string(kSource) + ": trailing bytes");
}

Collection collect_shared(Processes& processes, Collector& collector, const Agent& agent, std::uint64_t seed,
                          std::uint64_t family, std::int64_t first, int count, const CollectOptions& options) {
  if (processes.size() == 1) return collector.collect(agent, seed, family, first, count, options);
  const auto t0 = std::chrono::steady_clock::now();
  const auto [lo, hi] = rank_share(static_cast<std::size_t>(count), processes.rank(), processes.size());
  const Collection mine =
      collector.collect(agent, seed, family, first + static_cast<std::int64_t>(lo), static_cast<int>(hi - lo), options);
  Collection all(collector.pixels(), agent.critic_inputs());
  for (const std::string& piece : processes.all_gather(pack_collection(mine))) unpack_collection(piece, all);
  // In episode order, from zero, as Collector::collect adds them.
  for (const AuxBands& a : all.aux_episodes) all.aux.add(a);
  all.timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return all;
}

}  // namespace pinpoint::train

#include "ground/train/checkpoint.hpp"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ground/train/serial.hpp"
#include "common/error.hpp"
#include "common/file.hpp"
#include "common/csv.hpp"
#include "common/output_files.hpp"

namespace pinpoint::train {

namespace {
const char* const kMagic = "PINPOINT-TRAIN-CHECKPOINT";

// count, then mean and M2 per dimension.
std::vector<double> stats_state(const ppo::RunningMeanVar& s) {
  std::vector<double> v{s.count()};
  for (int i = 0; i < s.dims(); ++i) v.push_back(s.mean(i));
  for (int i = 0; i < s.dims(); ++i) v.push_back(s.m2(i));
  return v;
}

// The checksum trailer: 8 tag bytes, then FNV-1a 64 of every byte before the tag
// (little-endian). Files of builds before the trailer are read unverified, with a note.
const char kSumTag[] = "PPCKSUM1";
constexpr std::size_t kTrailerBytes = 16;

std::uint64_t fnv1a64(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

bool has_trailer(const std::string& bytes) {
  return bytes.size() >= kTrailerBytes && bytes.compare(bytes.size() - kTrailerBytes, 8, kSumTag, 8) == 0;
}

std::string hex64(std::uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// Refuses NaN and infinities: a diverged or corrupted run must not fly or be exported.
template <class T>
void check_finite(const std::vector<T>& v, const char* what, const std::string& source) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw InputError(source + ": checkpoint " + what + " " + std::to_string(i) + " of " + std::to_string(v.size()) +
                       " is " + (std::isnan(v[i]) ? "NaN" : "infinite") + " (a diverged or corrupted run); refused");
    }
  }
}

void restore_stats(const std::vector<double>& v, ppo::RunningMeanVar& s, const std::string& source) {
  const std::size_t D = static_cast<std::size_t>(s.dims());
  if (v.size() != 1 + 2 * D) throw InputError(source + ": checkpoint statistics have the wrong size");
  s.restore(v[0], std::vector<double>(v.begin() + 1, v.begin() + 1 + static_cast<long>(D)),
            std::vector<double>(v.begin() + 1 + static_cast<long>(D), v.end()));
}
}  // namespace

void capture(Agent& agent, Checkpoint& ck) {
  nn::Vec<float> v;
  nn::get_values(agent.params(), v);
  ck.params.assign(v.data(), v.data() + v.size());
  ppo::Adam& a = agent.optimiser();
  ck.adam_m.assign(a.m().data(), a.m().data() + a.m().size());
  ck.adam_v.assign(a.v().data(), a.v().data() + a.v().size());
  ck.adam_steps = a.steps();
  ck.clip = agent.clip();
  ck.image_stats = stats_state(agent.image_stats);
  ck.vec_stats = stats_state(agent.vec_stats);
  ck.state_stats = stats_state(agent.state_stats);
  ck.critic_stats = stats_state(agent.critic_stats);
}

std::string non_finite_field(const Checkpoint& ck) {
  auto bad = [](const auto& v) {
    for (const auto x : v) {
      if (!std::isfinite(x)) return true;
    }
    return false;
  };
  if (bad(ck.params)) return "params";
  if (bad(ck.adam_m)) return "adam_m";
  if (bad(ck.adam_v)) return "adam_v";
  if (bad(ck.image_stats) || bad(ck.vec_stats) || bad(ck.state_stats) || bad(ck.critic_stats))
    return "input statistics";
  if (!std::isfinite(ck.clip)) return "clip";
  if (bad(ck.readout)) return "state read-out";
  return "";
}

void restore(const Checkpoint& ck, Agent& agent, const std::string& source) {
  const auto n = static_cast<std::size_t>(nn::param_count(agent.params()));
  if (ck.params.size() != n || ck.adam_m.size() != n || ck.adam_v.size() != n) {
    throw InputError(source + ": checkpoint holds " + std::to_string(ck.params.size()) +
                     " parameters, the configured networks have " + std::to_string(n));
  }
  nn::Vec<float> v = Eigen::Map<const nn::Vec<float>>(ck.params.data(), static_cast<Eigen::Index>(n));
  nn::set_values(agent.params(), v);
  agent.restore_adam_steps(ck.adam_steps);
  ppo::Adam& a = agent.optimiser();
  for (std::size_t i = 0; i < n; ++i) {
    a.m()[static_cast<Eigen::Index>(i)] = ck.adam_m[i];
    a.v()[static_cast<Eigen::Index>(i)] = ck.adam_v[i];
  }
  agent.set_clip(ck.clip);
  // The statistics of the other mode's inputs are never updated nor used: restored when
  // they fit, passed over when an older build stored another input width (an image-mode
  // checkpoint from before the state input grew its symlog copies).
  const bool image = agent.mode() == Mode::kImage;
  auto unused = [&](const std::vector<double>& v, ppo::RunningMeanVar& s) {
    if (v.size() == 1 + 2 * static_cast<std::size_t>(s.dims())) restore_stats(v, s, source);
  };
  if (image) {
    restore_stats(ck.image_stats, agent.image_stats, source);
    restore_stats(ck.vec_stats, agent.vec_stats, source);
    unused(ck.state_stats, agent.state_stats);
  } else {
    unused(ck.image_stats, agent.image_stats);
    unused(ck.vec_stats, agent.vec_stats);
    restore_stats(ck.state_stats, agent.state_stats, source);
  }
  restore_stats(ck.critic_stats, agent.critic_stats, source);
}

std::unique_ptr<Agent> restore_agent(const Checkpoint& ck, const std::string& source) {
  const TrainConfig tc = parse_train_config(ck.train_toml, source + " (train)");
  auto agent = std::make_unique<Agent>(tc, ck.seed);
  restore(ck, *agent, source);
  return agent;
}

bool looks_like_checkpoint(const std::string& bytes) {
  ByteWriter w;
  w.str(kMagic);
  return bytes.compare(0, w.bytes().size(), w.bytes()) == 0;
}

std::string serialise_checkpoint(const Checkpoint& ck) {
  ByteWriter w;
  w.str(kMagic);
  w.u64(kCheckpointVersion);
  w.str(ck.mode);
  w.str(ck.config_toml);
  w.str(ck.train_toml);
  w.u64(ck.seed);
  w.i64(ck.updates);
  w.i64(ck.episodes);
  w.i64(ck.env_steps);
  w.f64(ck.wall_s);
  w.u64(ck.warmed_up ? 1 : 0);
  w.f32s(ck.params.data(), ck.params.size());
  w.f64s(ck.adam_m.data(), ck.adam_m.size());
  w.f64s(ck.adam_v.data(), ck.adam_v.size());
  w.i64(ck.adam_steps);
  w.f64(ck.clip);
  for (const auto* s : {&ck.image_stats, &ck.vec_stats, &ck.state_stats, &ck.critic_stats}) {
    w.f64s(s->data(), s->size());
  }
  w.f32s(ck.readout.data(), ck.readout.size());
  std::string bytes = w.bytes();
  const std::uint64_t sum = fnv1a64(bytes.data(), bytes.size());
  ByteWriter t;
  t.u64(sum);
  bytes.append(kSumTag, 8);
  bytes += t.bytes();
  return bytes;
}

namespace {
// The payload of a checkpoint file: without its checksum trailer, after checking the sum.
// A file without the trailer is either from a build before checksums or one whose trailer
// was cut off: nothing tells them apart, so it is read only when asked for.
std::string verified_payload(const std::string& file, const std::string& source) {
  if (has_trailer(file)) {
    std::uint64_t stored = 0;
    for (int i = 0; i < 8; ++i) {
      stored |= static_cast<std::uint64_t>(static_cast<unsigned char>(file[file.size() - 8 + i])) << (8 * i);
    }
    const std::uint64_t computed = fnv1a64(file.data(), file.size() - kTrailerBytes);
    if (stored != computed) {
      throw InputError(source + ": checkpoint checksum mismatch (stored " + hex64(stored) + ", computed " +
                       hex64(computed) + "): the file is corrupt or was edited; refused");
    }
    return file.substr(0, file.size() - kTrailerBytes);
  }
  const char* allow = std::getenv("PINPOINT_UNVERIFIED_CHECKPOINTS");
  if (allow == nullptr || std::string(allow) != "1") {
    throw InputError(source +
                     ": checkpoint without a checksum trailer (cut off, or written before checksums): "
                     "refused; to read it unverified anyway, set PINPOINT_UNVERIFIED_CHECKPOINTS=1");
  }
  std::fprintf(stderr, "%s: note: checkpoint without a checksum, read unverified (PINPOINT_UNVERIFIED_CHECKPOINTS=1)\n",
               source.c_str());
  return file;
}

void check_checkpoint_finite(const Checkpoint& ck, const std::string& source) {
  check_finite(ck.params, "parameter", source);
  check_finite(ck.readout, "state read-out parameter", source);
  check_finite(ck.adam_m, "Adam first moment", source);
  check_finite(ck.adam_v, "Adam second moment", source);
  for (const auto* st : {&ck.image_stats, &ck.vec_stats, &ck.state_stats, &ck.critic_stats}) {
    check_finite(*st, "input statistic", source);
  }
  check_finite(std::vector<double>{ck.clip, ck.wall_s}, "scalar (clip, wall time)", source);
}
}  // namespace

Checkpoint parse_checkpoint(const std::string& file, const std::string& source) {
  const std::string bytes = verified_payload(file, source);
  ByteReader r(bytes, source);
  if (bytes.size() < 8 || r.str() != kMagic) throw InputError(source + ": not a pinpoint training checkpoint");
  const std::uint64_t version = r.u64();
  if (version != 1 && version != kCheckpointVersion) {
    throw InputError(source + ": checkpoint format version " + std::to_string(version) + ", expected 1 to " +
                     std::to_string(kCheckpointVersion));
  }
  Checkpoint ck;
  ck.mode = r.str();
  ck.config_toml = r.str();
  ck.train_toml = r.str();
  ck.seed = r.u64();
  ck.updates = r.i64();
  ck.episodes = r.i64();
  ck.env_steps = r.i64();
  ck.wall_s = r.f64();
  ck.warmed_up = r.u64() != 0;
  ck.params = r.f32s();
  ck.adam_m = r.f64s();
  ck.adam_v = r.f64s();
  ck.adam_steps = r.i64();
  ck.clip = r.f64();
  ck.image_stats = r.f64s();
  ck.vec_stats = r.f64s();
  ck.state_stats = r.f64s();
  ck.critic_stats = r.f64s();
  if (version >= 2) ck.readout = r.f32s();
  if (!r.at_end()) throw InputError(source + ": trailing bytes after the checkpoint (corrupt checksum trailer?)");
  check_checkpoint_finite(ck, source);
  return ck;
}

Checkpoint read_checkpoint(const std::string& path) {
  check_readable_file(path, "a training checkpoint");  // not a folder, FIFO or device (/dev/zero never ends)
  return parse_checkpoint(read_file(path, "checkpoint"), path);
}

void write_checkpoint(const std::string& path, const Checkpoint& ck) {
  // Never over a good one: the caller stops the run first (Trainer), this is the last guard.
  const std::string bad = non_finite_field(ck);
  if (!bad.empty())
    throw InputError(path + ": not written: the " + bad + " hold a non-finite value (the run diverged)");
  write_file_atomic(path, serialise_checkpoint(ck));
}

}  // namespace pinpoint::train

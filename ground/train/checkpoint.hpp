// ground/train/checkpoint.hpp - everything a run needs to continue bit-identically:
// configuration (TOML text of the world and of [train]), seed, mode, counters, every
// parameter (policy, log-std, critic; the updater's list order), Adam moments and step
// count, the clip parameter, the running statistics (count, mean, M2 of each
// ppo::RunningMeanVar) and the warm-up flag. The random
// streams need no stored state: rollouts derive theirs from (seed, episode index) and
// the updater's shuffle from (seed, update index) (agent.hpp, collector.hpp).
//
// File: binary (serial.hpp), magic "PINPOINT-TRAIN-CHECKPOINT" + format version, then a
// checksum trailer ("PPCKSUM1" + FNV-1a 64 of every byte before it), written atomically
// (temp file + rename, sim/results_io.hpp write_file_atomic). parse_checkpoint refuses a
// checksum mismatch and non-finite parameters, moments or statistics; a file without
// the trailer (older builds) is read with a note on stderr.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ground/train/agent.hpp"

namespace pinpoint::train {

// 2: the state read-out (readout.hpp) follows the statistics; version 1 files are read
// with none.
inline constexpr std::uint64_t kCheckpointVersion = 2;

struct Checkpoint {
  std::string mode;  // "image" / "state"
  std::string config_toml;
  std::string train_toml;
  std::uint64_t seed = 0;
  std::int64_t updates = 0;    // completed PPO updates
  std::int64_t episodes = 0;   // training episodes collected (warm-up excluded)
  std::int64_t env_steps = 0;  // their environment steps
  double wall_s = 0.0;         // training wall time so far (all sessions)
  bool warmed_up = false;
  std::vector<float> params;
  std::vector<double> adam_m, adam_v;
  std::int64_t adam_steps = 0;
  double clip = 0.0;
  std::vector<double> image_stats, vec_stats, state_stats, critic_stats;
  // The state read-out fitted to this policy (readout.hpp; empty: none). Training never
  // writes it: a policy that learns on makes its read-out stale.
  std::vector<float> readout;
};

// The name of the first field holding a NaN or an infinity ("params", "adam_m", ...), or "".
std::string non_finite_field(const Checkpoint& ck);
// The learnable state of `agent` (counters and text fields are left to the caller).
void capture(Agent& agent, Checkpoint& ck);
// Writes it back into an agent built from the same configuration; throws InputError
// (naming `source`) on a size mismatch (parse_checkpoint refuses non-finite values).
void restore(const Checkpoint& ck, Agent& agent, const std::string& source);

// A new agent from the checkpoint's [train] configuration and seed, restored from it
// (InputError naming `source` when the configuration or the sizes do not fit).
std::unique_ptr<Agent> restore_agent(const Checkpoint& ck, const std::string& source);

// Whether `bytes` start like a checkpoint file (its magic), whatever follows.
bool looks_like_checkpoint(const std::string& bytes);

std::string serialise_checkpoint(const Checkpoint& ck);
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source);
Checkpoint read_checkpoint(const std::string& path);
// Refuses (InputError) a checkpoint with a non-finite value: the file keeps its last good one.
void write_checkpoint(const std::string& path, const Checkpoint& ck);

}  // namespace pinpoint::train

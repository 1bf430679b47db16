// ground/train/export_policy.hpp - from an image-mode checkpoint to the flight module's
// weight header (ground/export's writer; the quantised twin made by flight's own
// quantise_blob), with provenance: command, configuration ([train] and the world), seed,
// updates / episodes / environment steps / wall time trained, the source commit (git
// rev-parse HEAD when available) and the measured action errors on recorded observation
// sequences (the checkpoint's policy flown deterministically through the training
// environment):
//   float: flight policy_step<ArithF32> vs the trainer's forward pass (the mean action)
//   fixed: flight policy_step<ArithQ15> on the quantised blob vs the trainer's mean
// Errors are max |a_flight - a_trainer| / max(1, |a_trainer|) over every step and axis
// (absolute on actions in [-1, 1], relative beyond).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ground/train/checkpoint.hpp"
#include "ground/train/collector.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::train {

struct ActionErrors {
  double max_error = 0.0;
  long steps = 0;
};

// The flight blob of an image-mode agent with its frozen input normalisation (finalised).
std::unique_ptr<pinpoint::flight::WeightBlobF32> agent_blob(const Agent& agent);

// Flight policy_step (float or fixed) over the recorded sequences vs their stored means.
ActionErrors float_action_errors(const pinpoint::flight::WeightBlobF32& blob, const std::vector<RecordedEpisode>& rec);
ActionErrors fixed_action_errors(const pinpoint::flight::WeightBlobQ15& blob, const std::vector<RecordedEpisode>& rec);

// The flight executive (init / reset / step, float, configured by `config`: the world's,
// bridge/flight_config.hpp) over the recorded sequences: max of
// |T_exec - action_to_thrust(mean)| / Tmax over the steps where the executive inferred;
// `skipped` counts the steps it did not (input faults, e.g. blank frames).
struct ExecutiveErrors {
  double max_error = 0.0;
  long steps = 0;
  long skipped = 0;
  int init_status = 0;
};
ExecutiveErrors executive_errors(const pinpoint::flight::WeightBlobF32& blob, const std::vector<RecordedEpisode>& rec,
                                 const pinpoint::flight::FlightConfig& config);

// The state read-out (weight format 5) along the recorded sequences: fixed against float,
// each arithmetic on its own hidden state: the largest |r_fixed - r_float| [m] and
// |v_fixed - v_float| [m/s] of any axis and step.
struct EstimateErrors {
  double max_pos_m = 0.0, max_vel_mps = 0.0;
  long steps = 0;
};
EstimateErrors estimate_errors(const pinpoint::flight::WeightBlobF32& f32, const pinpoint::flight::WeightBlobQ15& q15,
                               const std::vector<RecordedEpisode>& rec);

struct ExportResult {
  std::unique_ptr<pinpoint::flight::WeightBlobF32> f32;
  std::unique_ptr<pinpoint::flight::WeightBlobQ15> q15;
  ActionErrors float_errors, fixed_errors;
  EstimateErrors estimate_errors;  // filled when the checkpoint carries a state read-out
  std::string provenance;
};

// Restores the checkpoint into an agent, records `episodes` deterministic flights
// (stream family kExportFamily) in environments from make_factory(config), and measures.
// Throws InputError for a state-mode checkpoint (its policy is not the flight network).
inline constexpr std::uint64_t kExportFamily = 0x65787072ULL;  // "expr"
ExportResult export_checkpoint(const Checkpoint& ck, const std::string& source,
                               const std::function<EnvironmentFactory(const Config&)>& make_factory, int episodes,
                               const std::string& command);
// The source commit (git rev-parse HEAD in `dir`), or "unknown".
std::string source_commit(const std::string& dir);

}  // namespace pinpoint::train

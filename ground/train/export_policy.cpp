#include "ground/train/export_policy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ground/nn/flight_blob.hpp"
#include "ground/train/readout.hpp"
#include "bridge/flight_config.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/policy.hpp"
#include "common/error.hpp"

namespace pinpoint::train {

namespace fl = pinpoint::flight;

std::unique_ptr<fl::WeightBlobF32> agent_blob(const Agent& agent) {
  if (agent.mode() == Mode::kImage && !agent.image_policy.recurrent) {
    throw InputError(
        "a feed-forward (recurrent = false) image policy has no flight blob: the flight module is the CNN-GRU; "
        "it flies in-process only (pinpoint eval --weights CHECKPOINT, float)");
  }
  auto blob = std::make_unique<fl::WeightBlobF32>();
  nn::to_flight_blob(agent.image_policy, agent.frozen().image, *blob);
  return blob;
}

namespace {
double action_error(float flight, float trainer) {
  return std::fabs(static_cast<double>(flight) - trainer) / std::max(1.0, std::fabs(static_cast<double>(trainer)));
}

template <class A>
ActionErrors policy_errors(const typename A::Blob& blob, const std::vector<RecordedEpisode>& rec) {
  auto state = std::make_unique<fl::PolicyState<A>>();
  auto scratch = std::make_unique<fl::PolicyScratch<A>>();
  fl::policy_clear_scratch(*scratch);
  ActionErrors e;
  for (const auto& ep : rec) {
    fl::policy_reset(*state);
    for (const auto& s : ep) {
      float a[3];
      fl::policy_step<A>(blob, s.inputs.pixels, s.inputs.altitude_m, s.inputs.vz_mps, s.context, *state, *scratch, a);
      for (int i = 0; i < 3; ++i) e.max_error = std::max(e.max_error, action_error(a[i], s.mean[i]));
      ++e.steps;
    }
  }
  return e;
}
}  // namespace

ActionErrors float_action_errors(const fl::WeightBlobF32& blob, const std::vector<RecordedEpisode>& rec) {
  return policy_errors<fl::ArithF32>(blob, rec);
}
ActionErrors fixed_action_errors(const fl::WeightBlobQ15& blob, const std::vector<RecordedEpisode>& rec) {
  return policy_errors<fl::ArithQ15>(blob, rec);
}

EstimateErrors estimate_errors(const fl::WeightBlobF32& f32, const fl::WeightBlobQ15& q15,
                               const std::vector<RecordedEpisode>& rec) {
  auto sf = std::make_unique<fl::PolicyState<fl::ArithF32>>();
  auto cf = std::make_unique<fl::PolicyScratch<fl::ArithF32>>();
  auto sq = std::make_unique<fl::PolicyState<fl::ArithQ15>>();
  auto cq = std::make_unique<fl::PolicyScratch<fl::ArithQ15>>();
  fl::policy_clear_scratch(*cf);
  fl::policy_clear_scratch(*cq);
  EstimateErrors e;
  for (const auto& ep : rec) {
    fl::policy_reset(*sf);
    fl::policy_reset(*sq);
    for (const auto& s : ep) {
      float a[3];
      fl::policy_step<fl::ArithF32>(f32, s.inputs.pixels, s.inputs.altitude_m, s.inputs.vz_mps, s.context, *sf, *cf, a);
      fl::policy_step<fl::ArithQ15>(q15, s.inputs.pixels, s.inputs.altitude_m, s.inputs.vz_mps, s.context, *sq, *cq, a);
      const fl::StateEstimate ef = fl::policy_estimate<fl::ArithF32>(f32, *sf, *cf);
      const fl::StateEstimate eq = fl::policy_estimate<fl::ArithQ15>(q15, *sq, *cq);
      for (int i = 0; i < 3; ++i) {
        e.max_pos_m = std::max(e.max_pos_m, std::fabs(static_cast<double>(eq.r_m[i]) - ef.r_m[i]));
        e.max_vel_mps = std::max(e.max_vel_mps, std::fabs(static_cast<double>(eq.v_mps[i]) - ef.v_mps[i]));
      }
      ++e.steps;
    }
  }
  return e;
}

ExecutiveErrors executive_errors(const fl::WeightBlobF32& blob, const std::vector<RecordedEpisode>& rec,
                                 const fl::FlightConfig& cfg) {
  ExecutiveErrors e;
  const float tmax_n = cfg.tmax_n;
  auto g = std::make_unique<fl::GuidanceF32>();
  const fl::InitStatus st = fl::init(*g, cfg, blob);
  e.init_status = static_cast<int>(st);
  if (st != fl::InitStatus::kOk) return e;
  auto frame = std::make_unique<fl::FlightCameraFrame>();
  for (const auto& ep : rec) {
    fl::reset(*g);
    for (const auto& s : ep) {
      frame->t_us = s.frame_t_us;
      std::copy(s.inputs.pixels, s.inputs.pixels + fl::kImagePixels, frame->pixels);
      std::copy(s.inputs.sun_dir, s.inputs.sun_dir + 3, frame->sun_dir);
      const fl::FlightAltimeterSample alt{s.inputs.altitude_m, s.inputs.vz_mps, true};
      const fl::StepOutput o = fl::step(*g, s.inputs.frame_present ? frame.get() : nullptr, alt, s.t_us);
      if ((o.status & fl::kStatusInferred) == 0) {
        ++e.skipped;
        continue;
      }
      const fl::ThrustCommand ref = fl::action_to_thrust(s.mean, tmax_n);
      for (int i = 0; i < 3; ++i) {
        e.max_error = std::max(e.max_error, std::fabs(static_cast<double>(o.thrust_n[i]) - ref.thrust_n[i]) / tmax_n);
      }
      ++e.steps;
    }
  }
  return e;
}

std::string source_commit(const std::string& dir) {
  const std::string cmd = "git -C '" + dir + "' rev-parse HEAD 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return "unknown";
  std::array<char, 128> buf{};
  std::string out;
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  const int rc = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return rc == 0 && out.size() == 40 ? out : "unknown";
}

namespace {
std::string commented(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    out += "\n//   " + line;
  }
  return out;
}
}  // namespace

ExportResult export_checkpoint(const Checkpoint& ck, const std::string& source,
                               const std::function<EnvironmentFactory(const Config&)>& make_factory, int episodes,
                               const std::string& command) {
  if (ck.mode != "image") {
    throw InputError(source + ": a '" + ck.mode +
                     "' mode checkpoint cannot be exported (only image-mode policies are the flight network)");
  }
  const Config config = parse_config(ck.config_toml, source + " (config)");
  (void)flight_config(config, source + " (config)");  // a world the flight module cannot fly
  const std::unique_ptr<Agent> restored = restore_agent(ck, source);
  const Agent& agent = *restored;
  ExportResult r;
  r.f32 = agent_blob(agent);
  if (!ck.readout.empty()) nn::put_readout(readout_mlp(ck.readout, source), *r.f32);
  r.q15 = std::make_unique<fl::WeightBlobQ15>();
  fl::quantise_blob(*r.f32, *r.q15);
  std::vector<RecordedEpisode> rec;
  if (episodes > 0) {
    Collector col(config, make_factory(config), Mode::kImage, 1);
    rec = col.record(agent, ck.seed, kExportFamily, 0, episodes);
  }
  r.float_errors = float_action_errors(*r.f32, rec);
  r.fixed_errors = fixed_action_errors(*r.q15, rec);
  if (r.f32->estimate == 1u) r.estimate_errors = estimate_errors(*r.f32, *r.q15, rec);
  std::ostringstream p;
  p << command << "\n// checkpoint: " << source << " (mode image, seed " << ck.seed << ", " << ck.updates
    << " updates, " << ck.episodes << " episodes, " << ck.env_steps << " environment steps, " << ck.wall_s
    << " s training wall time)"
    << "\n// source commit: " << source_commit(PINPOINT_TRAIN_SOURCE_DIR) << "\n// measured on " << r.float_errors.steps
    << " recorded steps of " << rec.size() << " deterministic episodes (host instruction set " << PINPOINT_SIMD_NAME
    << "): max action error float " << r.float_errors.max_error << ", float->fixed " << r.fixed_errors.max_error;
  if (r.f32->estimate == 1u) {
    // On the measured line: its bits depend on the host instruction set like the action errors.
    p << "; state read-out float->fixed " << r.estimate_errors.max_pos_m << " m, " << r.estimate_errors.max_vel_mps
      << " m/s";
  }
  p << "\n// training configuration:" << commented(ck.train_toml)
    << "\n// world configuration:" << commented(ck.config_toml);
  r.provenance = p.str();
  return r;
}

}  // namespace pinpoint::train

#include "ground/train/weight_average.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "common/error.hpp"
#include "common/format.hpp"
#include "ground/train/agent.hpp"

namespace pinpoint::train {

namespace {
// The first field in which `b` is not of the same run as `a`, or "".
std::string run_mismatch(const Checkpoint& a, const Checkpoint& b) {
  if (a.mode != b.mode) return "mode (" + b.mode + ", not " + a.mode + ")";
  if (a.config_toml != b.config_toml) return "world configuration";
  if (a.train_toml != b.train_toml) return "[train] configuration";
  if (a.seed != b.seed) return "seed (" + std::to_string(b.seed) + ", not " + std::to_string(a.seed) + ")";
  if (a.params.size() != b.params.size()) {
    return "parameter count (" + std::to_string(b.params.size()) + ", not " + std::to_string(a.params.size()) + ")";
  }
  return "";
}

// max(|offset_a - offset_b| * scale_b, |scale_a - scale_b| / scale_b) over n inputs
// (normalised input = (x - offset) * scale).
double shift(const float* oa, const float* sa, const float* ob, const float* sb, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = std::abs(static_cast<double>(sb[i]));
    if (!(s > 0.0)) continue;
    m = std::max(
        {m, std::abs(static_cast<double>(oa[i]) - ob[i]) * s, std::abs(static_cast<double>(sa[i]) - sb[i]) / s});
  }
  return m;
}

// Over the policy's inputs: the critic, which does not fly, takes the latest's statistics.
double normalisation_shift(const FrozenNormalisation& a, const FrozenNormalisation& b) {
  const auto& ia = a.image;
  const auto& ib = b.image;
  double m = shift(&ia.image_offset, &ia.image_scale, &ib.image_offset, &ib.image_scale, 1);
  m = std::max(m, shift(&ia.altitude_offset, &ia.altitude_scale, &ib.altitude_offset, &ib.altitude_scale, 1));
  m = std::max(m, shift(&ia.vz_offset, &ia.vz_scale, &ib.vz_offset, &ib.vz_scale, 1));
  return std::max(m, shift(a.state_offset, a.state_scale, b.state_offset, b.state_scale, kStateInputs));
}
}  // namespace

WeightAverage average_checkpoints(const std::vector<Checkpoint>& cks, const std::vector<std::string>& sources) {
  if (cks.empty()) throw InputError("average: no checkpoints given");
  if (sources.size() != cks.size()) throw InputError("average: one source name per checkpoint");
  std::size_t latest = 0;
  for (std::size_t i = 1; i < cks.size(); ++i) {
    const std::string why = run_mismatch(cks[0], cks[i]);
    if (!why.empty()) throw InputError(sources[i] + ": not of the same run as " + sources[0] + ": its " + why);
    if (cks[i].updates > cks[latest].updates) latest = i;
  }
  WeightAverage out;
  std::vector<FrozenNormalisation> norms;  // each checkpoint's agent built once
  for (std::size_t i = 0; i < cks.size(); ++i) norms.push_back(restore_agent(cks[i], sources[i])->frozen());
  for (std::size_t i = 0; i < cks.size(); ++i) {
    const double d = normalisation_shift(norms[i], norms[latest]);
    if (d > kMaxNormalisationShift) {
      throw InputError(sources[i] + ": its input normalisation is " + format_double(100.0 * d) + " % away from " +
                       sources[latest] + "'s (at most " + format_double(100.0 * kMaxNormalisationShift) +
                       " %): take checkpoints from later in the run");
    }
    out.normalisation_shift = std::max(out.normalisation_shift, d);
  }
  std::vector<double> sum(cks[0].params.size(), 0.0);
  for (const Checkpoint& c : cks) {
    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += static_cast<double>(c.params[k]);
  }
  out.checkpoint = cks[latest];
  const double n = static_cast<double>(cks.size());
  for (std::size_t k = 0; k < sum.size(); ++k) out.checkpoint.params[k] = static_cast<float>(sum[k] / n);
  out.checkpoint.readout.clear();
  return out;
}

}  // namespace pinpoint::train

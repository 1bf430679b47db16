#include "bridge/flight_fault.hpp"

#include <cmath>

#include "common/error.hpp"
#include "common/format.hpp"
#include "common/rng.hpp"

namespace pinpoint {
namespace {

double parse_seconds(const std::string& text, const std::string& option, const std::string& spec) {
  size_t used = 0;
  double v = std::nan("");
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v < 0.0) {
    throw InputError(option + ": '" + spec + "': '" + text + "' is not a time in seconds (finite, >= 0)");
  }
  return v;
}

}  // namespace

FlightFault parse_flight_fault(const std::string& spec, const std::string& option) {
  FlightFault f;
  if (spec == "none") return f;
  const size_t at = spec.find('@');
  const std::string kind = spec.substr(0, at);
  const std::string known = " (known: none, weight-flip@T, stuck-thrust@T, frozen-frame@T+D; T, D in seconds)";
  if (at == std::string::npos) throw InputError(option + ": '" + spec + "' has no onset '@T'" + known);
  std::string when = spec.substr(at + 1);
  if (kind == "frozen-frame") {
    const size_t plus = when.find('+');
    if (plus == std::string::npos) throw InputError(option + ": '" + spec + "' has no duration '+D'" + known);
    f.duration_s = parse_seconds(when.substr(plus + 1), option, spec);
    when = when.substr(0, plus);
    f.kind = FlightFaultKind::kFrozenFrame;
  } else if (kind == "weight-flip") {
    f.kind = FlightFaultKind::kWeightFlip;
  } else if (kind == "stuck-thrust") {
    f.kind = FlightFaultKind::kStuckThrust;
  } else {
    throw InputError(option + ": unknown fault '" + kind + "'" + known);
  }
  f.t_s = parse_seconds(when, option, spec);
  return f;
}

std::string flight_fault_name(const FlightFault& f) {
  switch (f.kind) {
    case FlightFaultKind::kNone:
      return "none";
    case FlightFaultKind::kWeightFlip:
      return "weight-flip@" + format_double(f.t_s);
    case FlightFaultKind::kStuckThrust:
      return "stuck-thrust@" + format_double(f.t_s);
    case FlightFaultKind::kFrozenFrame:
      return "frozen-frame@" + format_double(f.t_s) + "+" + format_double(f.duration_s);
  }
  return "none";
}

std::uint64_t fault_bit(const FlightFault& f, std::int64_t scenario_id, std::uint64_t blob_bytes) {
  Rng rng(derive_seed(f.seed, static_cast<std::uint64_t>(scenario_id)));
  return rng.uniform_index(8 * blob_bytes);
}

void flip_bit(std::uint8_t* bytes, std::uint64_t n, std::uint64_t bit) {
  if (bit / 8 < n) bytes[bit / 8] = static_cast<std::uint8_t>(bytes[bit / 8] ^ (1u << (bit % 8)));
}

void stick_thrust(flight::WeightBlobF32& w) { w.fc3.bias[2] = 1.0e3f; }
// The layer's bias exponent at its floor (the executive clamps it to acc_frac - 30) and
// the z bias at 2^30: 2^60 in the accumulator, which saturates the output. The exponent
// is the layer's, so the x and y biases are zeroed to keep them in range.
void stick_thrust(flight::WeightBlobQ15& w) {
  w.fc3.q.bias_frac = -1000;
  w.fc3.bias[0] = 0;
  w.fc3.bias[1] = 0;
  w.fc3.bias[2] = std::int32_t{1} << 30;
}

}  // namespace pinpoint

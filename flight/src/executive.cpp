// The guidance executive (executive.hpp): input checks, the safe response, telemetry.
#include "pinpoint/flight/executive.hpp"

#include <cstdint>

#include "pinpoint/flight/crc32.hpp"

namespace pinpoint::flight {
namespace {

bool finite(float v) { return finite_f32(v); }

// later - earlier for later >= earlier, without overflow at the int64 ends: the true
// difference always fits in uint64 (two's-complement wrap-around of the unsigned
// subtraction is defined).
std::uint64_t elapsed_us(TimeUs later, TimeUs earlier) {
  return static_cast<std::uint64_t>(later) - static_cast<std::uint64_t>(earlier);
}

std::uint32_t check_time(const ExecutiveState& e, const FlightConfig& c, TimeUs t_us) {
  if (!e.has_call) {
    return 0u;
  }
  if (t_us == e.last_call_us) {
    return kFaultTimeRepeated;
  }
  if (t_us < e.last_call_us) {
    return kFaultTimeBackwards;
  }
  const std::uint64_t dt = elapsed_us(t_us, e.last_call_us);
  const auto period = static_cast<std::uint64_t>(c.period_us);  // config_valid: > 0
  const std::uint64_t error = dt > period ? dt - period : period - dt;
  return error > static_cast<std::uint64_t>(c.period_tolerance_us) ? std::uint32_t{kFaultOffRate}
                                                                   : std::uint32_t{0};
}

std::uint32_t check_frame_time(const ExecutiveState& e, const FlightConfig& c,
                               const FlightCameraFrame& f, TimeUs t_us) {
  if (e.has_frame && f.t_us == e.last_frame_us) {
    return kFaultFrameRepeated;
  }
  if (f.t_us > t_us || elapsed_us(t_us, f.t_us) > static_cast<std::uint64_t>(c.max_frame_age_us) ||
      (e.has_frame && f.t_us < e.last_frame_us)) {
    return kFaultFrameStale;
  }
  return 0u;
}

template <class A>
void count_faults(FlightGuidance<A>& g, std::uint32_t faults) {
  for (int b = 0; b < kFaultBitCount; ++b) {
    if ((faults & (1u << b)) != 0u) {
      ++g.telemetry.fault_counts[b];
    }
  }
}

template <class A>
StepOutput safe_response(FlightGuidance<A>& g, std::uint32_t faults) {
  StepOutput out{{0.0f, 0.0f, 0.0f}, faults, {}, 0u};
  ++g.telemetry.consecutive_faulted;
  const bool hold =
      g.exec.has_valid_command && g.telemetry.consecutive_faulted <= g.config.hold_steps;
  if (hold) {
    for (int i = 0; i < 3; ++i) {
      out.thrust_n[i] = g.exec.last_command_n[i];
    }
    out.status |= kStatusHold;
    ++g.telemetry.holds;
  } else {
    out.thrust_n[2] = g.config.fallback_thrust_up_n;
    out.status |= kStatusFallback;
    ++g.telemetry.fallbacks;
  }
  return out;
}

template <class A>
const std::uint8_t* blob_bytes(const FlightGuidance<A>& g) {
  return reinterpret_cast<const std::uint8_t*>(g.weights);
}

// One slice of a memory scrub over `size` bytes from `bytes`: true once a pass has ended
// on another CRC than init()'s (and on every step after).
bool scrub_slice(WeightScrub& s, const std::uint8_t* bytes, std::uint32_t size,
                 std::uint32_t per_step) {
  if (!s.failed && per_step > 0u) {
    const std::uint32_t left = size - s.offset;
    const std::uint32_t n = per_step < left ? per_step : left;
    s.running = crc32(bytes + s.offset, n, s.running);
    s.offset += n;
    if (s.offset == size) {
      s.failed = s.running != s.reference;
      ++s.passes;
      s.running = 0u;
      s.offset = 0u;
    }
  }
  return s.failed;
}

// The weight scrub: kFaultWeights once it failed.
template <class A>
std::uint32_t scrub_weights(FlightGuidance<A>& g) {
  constexpr auto size = static_cast<std::uint32_t>(sizeof(typename A::Blob));
  return scrub_slice(g.scrub, blob_bytes(g), size, g.config.scrub_bytes_per_step)
             ? std::uint32_t{kFaultWeights}
             : std::uint32_t{0};
}

// The map scrub: once it failed, the navigator stops using the map (monitor_state's map
// cleared: no fixes, the altimeter against the target height, the read-out fused again)
// and kStatusMapFault is set; the network, whose weights are sound, flies on.
template <class A>
std::uint32_t scrub_map(FlightGuidance<A>& g) {
  if (g.map == nullptr) {
    return 0u;
  }
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(g.map);
  if (!scrub_slice(g.map_scrub, bytes, static_cast<std::uint32_t>(sizeof(TrnMapBlob)),
                   g.config.scrub_bytes_per_step)) {
    return 0u;
  }
  g.monitor.map = nullptr;
  return kStatusMapFault;
}

}  // namespace

bool config_valid(const FlightConfig& c) {
  const bool finite_all = finite(c.tmax_n) && finite(c.altitude_min_m) &&
                          finite(c.altitude_max_m) && finite(c.vz_min_mps) &&
                          finite(c.vz_max_mps) && finite(c.blank_min_contrast) &&
                          finite(c.saturated_level) && finite(c.saturated_max_fraction) &&
                          finite(c.fallback_thrust_up_n);
  return finite_all && c.tmax_n > 0.0f && c.period_us == kGuidancePeriodUs &&
         c.period_tolerance_us >= 0 && c.period_tolerance_us < c.period_us &&
         c.max_frame_age_us >= 0 && c.altitude_min_m < c.altitude_max_m &&
         c.vz_min_mps < c.vz_max_mps && c.blank_min_contrast >= 0.0f && c.saturated_level > 0.0f &&
         c.saturated_level <= 1.0f && c.saturated_max_fraction >= 0.0f &&
         c.saturated_max_fraction <= 1.0f && c.hold_steps <= 1000u &&
         c.fallback_thrust_up_n >= 0.0f && c.fallback_thrust_up_n <= c.tmax_n &&
         c.scrub_bytes_per_step <= kMaxScrubBytesPerStep && monitor_config_valid(c.monitor);
}

std::uint32_t check_altimeter(const FlightConfig& c, const FlightAltimeterSample& a) {
  if (!a.valid) {
    return kFaultAltInvalid;
  }
  if (!finite(a.altitude_m) || !finite(a.vertical_velocity_mps)) {
    return kFaultAltNonFinite;
  }
  if (a.altitude_m < c.altitude_min_m || a.altitude_m > c.altitude_max_m ||
      a.vertical_velocity_mps < c.vz_min_mps || a.vertical_velocity_mps > c.vz_max_mps) {
    return kFaultAltRange;
  }
  return 0u;
}

std::uint32_t check_frame_pixels(const FlightConfig& c, const float* pixels) {
  bool bad = false;
  float lo = 1.0f;
  float hi = 0.0f;
  int saturated = 0;
  for (int i = 0; i < kImagePixels; ++i) {
    const float p = pixels[i];
    // NaN fails both comparisons; Inf fails the range.
    if (!(p >= 0.0f && p <= 1.0f)) {
      bad = true;
      continue;
    }
    lo = p < lo ? p : lo;
    hi = p > hi ? p : hi;
    saturated += p >= c.saturated_level ? 1 : 0;
  }
  if (bad) {
    return kFaultFramePixel;
  }
  std::uint32_t faults = 0u;
  if (hi - lo < c.blank_min_contrast) {
    faults |= kFaultFrameBlank;
  }
  if (static_cast<float>(saturated) > c.saturated_max_fraction * static_cast<float>(kImagePixels)) {
    faults |= kFaultFrameSaturated;
  }
  return faults;
}

std::uint32_t check_frame_sun(const FlightCameraFrame& f) {
  for (float v : f.sun_dir) {
    // NaN fails the comparison; Inf fails the range.
    if (!(v >= -1.0f && v <= 1.0f)) {
      return kFaultFrameSun;
    }
  }
  return 0u;
}

template <class A>
void reset(FlightGuidance<A>& g) {
  policy_reset(g.policy);
  g.exec = ExecutiveState{false, 0, false, 0, false, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {}};
  accel_context_reset(g.exec.accel, accel_model(g.config));
  g.telemetry = Telemetry{};
  monitor_reset(g.monitor, g.config.monitor, g.map_scrub.failed ? nullptr : g.map);
}

template <class A>
InitStatus init(FlightGuidance<A>& g, const FlightConfig& config, const typename A::Blob& weights,
                const TrnMapBlob* map) {
  g.initialised = false;
  g.weights = nullptr;
  g.map = nullptr;
  g.scrub = WeightScrub{0u, 0u, 0u, 0u, false};
  g.map_scrub = WeightScrub{0u, 0u, 0u, 0u, false};
  policy_clear_scratch(g.scratch);
  reset(g);
  if (!config_valid(config)) {
    return InitStatus::kConfig;
  }
  const InitStatus s = validate_blob(weights);
  if (s != InitStatus::kOk) {
    return s;
  }
  if (map != nullptr && (!config.monitor.enabled || trn_map_valid(*map) != TrnMapStatus::kOk)) {
    return InitStatus::kMap;
  }
  g.config = config;
  g.map = map;
  monitor_reset(g.monitor, g.config.monitor, g.map);
  accel_context_reset(g.exec.accel, accel_model(g.config));
  g.weights = &weights;
  g.scrub = WeightScrub{crc32(blob_bytes(g), sizeof(weights)), 0u, 0u, 0u, false};
  if (map != nullptr) {
    g.map_scrub = WeightScrub{crc32(reinterpret_cast<const std::uint8_t*>(map), sizeof(TrnMapBlob)),
                              0u, 0u, 0u, false};
  }
  g.initialised = true;
  return InitStatus::kOk;
}

namespace {

// The state read-out of the state this step left, into `out` with kStatusEstimate, when
// the blob carries one and it is finite (a weight flipped in memory can make it NaN
// before the scrub sees the flip; the command's own check is kFaultNumeric).
template <class A>
void attach_estimate(FlightGuidance<A>& g, StepOutput& out) {
  if (g.weights->estimate != 1u) {
    return;
  }
  const StateEstimate e = policy_estimate<A>(*g.weights, g.policy, g.scratch);
  bool finite = true;
  for (int i = 0; i < 3; ++i) {
    finite = finite && finite_f32(e.r_m[i]) && finite_f32(e.v_mps[i]);
  }
  if (finite) {
    out.estimate = e;
    out.status |= kStatusEstimate;
  }
}

template <class A>
StepOutput checked_step(FlightGuidance<A>& g, const FlightCameraFrame* frame,
                        const FlightAltimeterSample& altimeter, TimeUs t_us) {
  if (!g.initialised) {
    // No trusted configuration: zero thrust, no inference (docs/icd.md).
    ++g.telemetry.fallbacks;
    count_faults(g, kFaultNotInitialised);
    return StepOutput{{0.0f, 0.0f, 0.0f}, kFaultNotInitialised | kStatusFallback, {}, 0u};
  }
  const FlightConfig& c = g.config;
  const std::uint32_t time_faults = check_time(g.exec, c, t_us);
  if (time_faults != kFaultTimeRepeated && time_faults != kFaultTimeBackwards) {
    g.exec.has_call = true;
    g.exec.last_call_us = t_us;
  }
  std::uint32_t faults = time_faults | scrub_weights(g);
  const std::uint32_t alt_faults = check_altimeter(c, altimeter);
  faults |= alt_faults;
  // The residual's memory follows every step's altimeter, flown by the network or not; a
  // call off the period (repeated, backwards, off rate) is not differenced across.
  float residual = g.exec.accel.residual;
  if (time_faults == 0u) {
    residual = accel_context_step(g.exec.accel, accel_model(c), g.exec.output_n, alt_faults == 0u,
                                  altimeter.vertical_velocity_mps);
  } else {
    g.exec.accel.has_prev = false;
  }
  if (frame == nullptr) {
    faults |= kFaultFrameMissing;
  } else {
    const std::uint32_t frame_faults = check_frame_time(g.exec, c, *frame, t_us) |
                                       check_frame_pixels(c, frame->pixels) |
                                       check_frame_sun(*frame);
    if (frame_faults == 0u) {
      g.exec.has_frame = true;
      g.exec.last_frame_us = frame->t_us;
    }
    faults |= frame_faults;
  }
  if (faults != 0u) {
    count_faults(g, faults);
    return safe_response(g, faults);
  }

  float action[3] = {0.0f, 0.0f, 0.0f};
  const PolicyContext ctx = policy_context(g.exec.output_n, c.tmax_n, frame->sun_dir, residual);
  policy_step<A>(*g.weights, frame->pixels, altimeter.altitude_m, altimeter.vertical_velocity_mps,
                 ctx, g.policy, g.scratch, action);
  ++g.telemetry.inferences;
  const ThrustCommand cmd = action_to_thrust(action, c.tmax_n);
  if (cmd.nonfinite) {
    // The hidden state is no longer trustworthy: zero it (as at an episode start).
    policy_reset(g.policy);
    count_faults(g, kFaultNumeric);
    return safe_response(g, kFaultNumeric);
  }
  StepOutput out{{cmd.thrust_n[0], cmd.thrust_n[1], cmd.thrust_n[2]}, kStatusInferred, {}, 0u};
  if (cmd.saturated) {
    out.status |= kStatusSaturated;
    ++g.telemetry.saturations;
  }
  attach_estimate(g, out);
  g.telemetry.consecutive_faulted = 0;
  g.exec.has_valid_command = true;
  for (int i = 0; i < 3; ++i) {
    g.exec.last_command_n[i] = cmd.thrust_n[i];
  }
  return out;
}

// The monitor's step on what checked_step saw and did; once it has latched, the
// fallback guidance's command replaces the output (the fault bits and the read-out stay).
template <class A>
void assure(FlightGuidance<A>& g, StepOutput& out, const FlightCameraFrame* frame,
            const FlightAltimeterSample& altimeter) {
  constexpr std::uint32_t kAltFaults = kFaultAltInvalid | kFaultAltNonFinite | kFaultAltRange;
  // A frame the navigator may match: present, on time and with sound pixels, on a call
  // that is not a repeat or backwards in time (the network may not have run: weights,
  // altimeter or numeric faults leave the frame as good as it was).
  constexpr std::uint32_t kFrameFaults =
      kFaultFrameMissing | kFaultFrameRepeated | kFaultFrameStale | kFaultFramePixel |
      kFaultFrameBlank | kFaultFrameSaturated | kFaultTimeRepeated | kFaultTimeBackwards;
  const bool inferred = (out.status & kStatusInferred) != 0u;
  const bool frame_ok = frame != nullptr && (out.status & kFrameFaults) == 0u && g.initialised;
  const MonitorInputs in{(out.status & kFaultWeights) != 0u,
                         (out.status & kFaultNumeric) != 0u,
                         (out.status & kAltFaults) == 0u,
                         altimeter.altitude_m,
                         altimeter.vertical_velocity_mps,
                         g.config.tmax_n,
                         inferred ? frame->pixels : nullptr,
                         frame_ok ? frame->pixels : nullptr,
                         (out.status & kStatusEstimate) != 0u ? &out.estimate : nullptr,
                         g.telemetry.steps};
  if (!monitor_step(g.monitor, g.config.monitor, in)) {
    return;
  }
  // config_valid holds period_us at kGuidancePeriodUs (a compile-time constant).
  fallback_step(g.monitor, g.config.monitor, in, static_cast<float>(kGuidancePeriodUs) * 1.0e-6f,
                out.thrust_n);
  out.status = (out.status & (kFaultMask | kStatusEstimate)) | kStatusAssured;
  out.assurance = g.monitor.latched;
}

}  // namespace

template <class A>
StepOutput step(FlightGuidance<A>& g, const FlightCameraFrame* frame,
                const FlightAltimeterSample& altimeter, TimeUs t_us) {
  ++g.telemetry.steps;
  StepOutput out = checked_step(g, frame, altimeter, t_us);
  const bool assured = g.initialised && g.config.monitor.enabled;
  if (assured) {
    out.status |= scrub_map(g);
    assure(g, out, frame, altimeter);
  }
  for (int i = 0; i < 3; ++i) {
    g.exec.output_n[i] = out.thrust_n[i];
  }
  if (assured) {
    // The navigator carries the output thrust to the next step's time.
    // config_valid holds period_us at kGuidancePeriodUs: a compile-time constant (no
    // int64-to-float conversion, which is a library call on Cortex-M7).
    constexpr float kPeriodS = static_cast<float>(kGuidancePeriodUs) * 1.0e-6f;
    nav_predict(g.monitor.nav, out.thrust_n, g.config.monitor, kPeriodS);
  }
  return out;
}

template InitStatus init<ArithF32>(GuidanceF32&, const FlightConfig&, const WeightBlobF32&,
                                   const TrnMapBlob*);
template InitStatus init<ArithQ15>(GuidanceQ15&, const FlightConfig&, const WeightBlobQ15&,
                                   const TrnMapBlob*);
template void reset<ArithF32>(GuidanceF32&);
template void reset<ArithQ15>(GuidanceQ15&);
template StepOutput step<ArithF32>(GuidanceF32&, const FlightCameraFrame*,
                                   const FlightAltimeterSample&, TimeUs);
template StepOutput step<ArithQ15>(GuidanceQ15&, const FlightCameraFrame*,
                                   const FlightAltimeterSample&, TimeUs);

}  // namespace pinpoint::flight

// pinpoint/flight/executive.hpp - the fixed-rate guidance executive (the flight API).
//
//   FlightGuidance<A> g;                    // caller-owned, one compile-time-sized struct
//   InitStatus s = init(g, config, blob);   // validates config + weight blob (table load)
//   reset(g);                               // episode start: zero hidden state, history
//   StepOutput o = step(g, &frame, alt, t_us);  // once per guidance period
//
// step() checks its inputs, runs the network only on clean inputs, maps the action to a
// thrust command and reports a status word; it never validates the weights again, never
// allocates, and every loop in it is bounded by compile-time sizes. Faults and the safe
// response are specified in docs/icd.md ("Faults"): on any input fault the network is
// not stepped (the hidden state keeps the last clean step), the last valid command is
// held for up to FlightConfig::hold_steps consecutive faulted steps, then the fallback command
// (0, 0, fallback_thrust_up_n) is output until a clean step. A changed weight memory
// (the scrub below: a single-event upset in the blob) is a fault that latches until the
// next init(). With FlightConfig::monitor.enabled the runtime assurance of monitor.hpp
// watches the network and, once it latches, its fallback guidance flies.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pinpoint/flight/arith.hpp"
#include "pinpoint/flight/context.hpp"
#include "pinpoint/flight/monitor.hpp"
#include "pinpoint/flight/policy.hpp"
#include "pinpoint/flight/shapes.hpp"
#include "pinpoint/flight/status.hpp"
#include "pinpoint/flight/thrust.hpp"
#include "pinpoint/flight/weights.hpp"

namespace pinpoint::flight {

// Time stamps are int64 microseconds on the caller's monotonic clock.
using TimeUs = std::int64_t;

// The guidance period the network was trained for (5 Hz): the recurrent state's time
// step, so init() refuses any other FlightConfig::period_us.
inline constexpr TimeUs kGuidancePeriodUs = 200000;

// The executive's configuration (the host derives it from the world's: docs/icd.md §11).
// Named Flight* like the other types below, which the simulator has namesakes of.
struct FlightConfig {
  float tmax_n = 6000.0f;                // thrust norm ceiling
  TimeUs period_us = kGuidancePeriodUs;  // guidance period
  TimeUs period_tolerance_us = 10000;    // |t - t_prev - period| above this: off rate
  TimeUs max_frame_age_us = 100000;      // frame must satisfy t - age <= t_frame <= t
  float altitude_min_m = -10.0f;         // accepted altimeter range (above ground)
  float altitude_max_m = 10000.0f;
  float vz_min_mps = -300.0f;  // accepted vertical velocity range
  float vz_max_mps = 300.0f;
  float blank_min_contrast = 1.0f / 256.0f;  // max - min pixel below this: blank frame
  float saturated_level = 0.999f;            // a pixel >= this is saturated
  float saturated_max_fraction = 0.5f;       // more saturated pixels than this: fault
  std::uint32_t hold_steps = 5;              // faulted steps that hold the last command
  float fallback_thrust_up_n = 2430.0f;      // then (0, 0, this): about hover at 1500 kg
  // Weight-memory scrub: bytes of the blob added to its running CRC-32 per step (0: off).
  // 4096 passes the float blob (220 184 B) in 54 steps (10.8 s), the fixed one in 28; a
  // flip is caught within two passes (the pass in progress may have read the byte before).
  std::uint32_t scrub_bytes_per_step = 4096;
  // Runtime assurance (monitor.hpp, docs/icd.md §12): off by default.
  MonitorConfig monitor;
};

struct FlightCameraFrame {
  TimeUs t_us;                 // exposure time stamp
  float sun_dir[3];            // unit vector to the sun, target frame, at t_us (from the
                               // ephemeris; the network's context: policy.hpp)
  float pixels[kImagePixels];  // [0, 1], row-major, row 0 = image top (+y of the target
                               // frame up, +x right)
};

struct FlightAltimeterSample {
  float altitude_m;             // above ground
  float vertical_velocity_mps;  // positive up
  bool valid;                   // the sensor's own validity flag
};

// Status word bits (StepOutput::status). Bits 0..15 are faults of this step.
enum StatusBit : std::uint32_t {
  kFaultNotInitialised = 1u << 0,  // init() did not succeed: fallback command, no inference
  kFaultAltInvalid = 1u << 1,      // FlightAltimeterSample::valid false
  kFaultAltNonFinite = 1u << 2,    // altitude or vertical velocity NaN/Inf
  kFaultAltRange = 1u << 3,        // outside [altitude_min_m, max] or [vz_min, vz_max]
  kFaultFrameMissing = 1u << 4,    // no frame (nullptr)
  kFaultFrameRepeated = 1u << 5,   // frame time stamp equal to the last accepted frame's
  kFaultFrameStale = 1u << 6,      // older than max_frame_age_us, in the future, or older
                                   // than the last accepted frame
  kFaultFramePixel = 1u << 7,      // a pixel NaN/Inf or outside [0, 1]
  kFaultFrameBlank = 1u << 8,      // contrast below blank_min_contrast
  kFaultFrameSaturated = 1u << 9,  // more than saturated_max_fraction pixels saturated
  kFaultTimeRepeated = 1u << 10,   // t_us equal to the previous call's
  kFaultTimeBackwards = 1u << 11,  // t_us before the previous call's
  kFaultOffRate = 1u << 12,        // spacing to the previous call off the period
  kFaultNumeric = 1u << 13,        // the network produced a non-finite action
  kFaultFrameSun = 1u << 14,       // a sun direction component NaN/Inf or outside [-1, 1]
  kFaultWeights = 1u << 15,        // the weight blob's memory changed since init() (scrub
                                   // CRC mismatch); latched until the next init()
  kStatusInferred = 1u << 16,      // the network ran and its command is output
  kStatusHold = 1u << 17,          // output = last valid command (held)
  kStatusFallback = 1u << 18,      // output = fallback command
  kStatusSaturated = 1u << 19,     // the command was clamped / norm-limited
  kStatusEstimate = 1u << 20,      // StepOutput::estimate is this step's state read-out
  kStatusAssured = 1u << 21,       // the monitor has latched: the fallback guidance's command
                                   // (ZEM/ZEV on the navigator) is output, for the rest of
                                   // the descent; StepOutput::assurance says why
  kStatusMapFault = 1u << 22,      // the map scrub found the map blob changed: the navigator
                                   // no longer uses it (latched until the next init())
};
inline constexpr int kFaultBitCount = 16;
inline constexpr std::uint32_t kFaultMask = (1u << kFaultBitCount) - 1u;

struct Telemetry {
  std::uint32_t steps;                         // step() calls since reset
  std::uint32_t inferences;                    // network steps
  std::uint32_t saturations;                   // commands clamped or norm-limited
  std::uint32_t holds;                         // steps that held the last command
  std::uint32_t fallbacks;                     // steps that output the fallback command
  std::uint32_t consecutive_faulted;           // current run of faulted steps
  std::uint32_t fault_counts[kFaultBitCount];  // per fault bit, steps that raised it
};

struct StepOutput {
  float thrust_n[3];     // target frame, N, ||T|| <= Tmax
  std::uint32_t status;  // StatusBit
  // The network's own estimate of its position and velocity (policy.hpp), telemetry that
  // never commands: set with kStatusEstimate when the network ran this step and the blob
  // carries a fitted read-out; zeros otherwise.
  StateEstimate estimate;
  std::uint32_t assurance;  // MonitorReason bits of the latching step (0: the network flies)
};

struct ExecutiveState {
  bool has_call;  // a previous call exists (since reset)
  TimeUs last_call_us;
  bool has_frame;  // a frame was accepted (since reset)
  TimeUs last_frame_us;
  bool has_valid_command;
  float last_command_n[3];  // the last network command (what a hold repeats)
  float output_n[3];        // the last command output, of any kind (the network's context)
  AccelContext accel;       // the context's acceleration residual (context.hpp)
};

// The weight-memory scrub: a CRC-32 of the blob's bytes taken by init() after the blob
// passed validation, recomputed a slice per step; a pass that ends on another value
// latches `failed`. reset() leaves it (the weights do not change between episodes).
struct WeightScrub {
  std::uint32_t reference;  // CRC-32 of the blob's bytes at init()
  std::uint32_t running;    // CRC-32 of bytes [0, offset) of this pass
  std::uint32_t offset;
  std::uint32_t passes;  // completed passes since init()
  bool failed;
};

// The vehicle model the context's residual compares against: the monitor's (the flight
// software's one vehicle model) and Tmax.
inline AccelModel accel_model(const FlightConfig& c) {
  return AccelModel{c.monitor.wet_mass_kg, c.monitor.exhaust_velocity_mps, c.monitor.gravity_mps2,
                    c.tmax_n};
}

template <class A>
struct FlightGuidance {
  FlightConfig config;
  const typename A::Blob* weights;  // validated by init(); in flash
  const TrnMapBlob* map;  // the navigator's map, validated by init(); in flash; or nullptr
  bool initialised;
  PolicyState<A> policy;
  PolicyScratch<A> scratch;
  ExecutiveState exec;
  Telemetry telemetry;
  WeightScrub scrub;
  WeightScrub map_scrub;  // the same over the map blob (when init() was given one)
  MonitorState monitor;
};

using GuidanceF32 = FlightGuidance<ArithF32>;
using GuidanceQ15 = FlightGuidance<ArithQ15>;

// RAM budgets (spec §11.1, docs/icd.md §8), checked here: the network's state and scratch
// <= 32 KiB; the whole instance, with the monitor and the map matcher's working memory,
// <= 64 KiB.
inline constexpr std::size_t kNetworkRamBudgetBytes = std::size_t{32} * 1024;
inline constexpr std::size_t kRamBudgetBytes = std::size_t{64} * 1024;
static_assert(sizeof(PolicyState<ArithF32>) + sizeof(PolicyScratch<ArithF32>) <=
                  kNetworkRamBudgetBytes,
              "float network state over budget");
static_assert(sizeof(PolicyState<ArithQ15>) + sizeof(PolicyScratch<ArithQ15>) <=
                  kNetworkRamBudgetBytes,
              "fixed network state over budget");
static_assert(sizeof(GuidanceF32) <= kRamBudgetBytes, "float guidance state over budget");
static_assert(sizeof(GuidanceQ15) <= kRamBudgetBytes, "fixed guidance state over budget");

// config_valid's ceiling on FlightConfig::scrub_bytes_per_step (above both blobs' sizes).
inline constexpr std::uint32_t kMaxScrubBytesPerStep = 262144;
bool config_valid(const FlightConfig& c);

// map: the terrain-relative navigation map the monitor's navigator matches frames on
// (trn.hpp), or nullptr (the navigator then fuses the network's read-out); a map needs
// config.monitor.enabled.
template <class A>
[[nodiscard]] InitStatus init(FlightGuidance<A>& g, const FlightConfig& config,
                              const typename A::Blob& weights, const TrnMapBlob* map = nullptr);
template <class A>
void reset(FlightGuidance<A>& g);
template <class A>
[[nodiscard]] StepOutput step(FlightGuidance<A>& g, const FlightCameraFrame* frame,
                              const FlightAltimeterSample& altimeter, TimeUs t_us);

// Input checks, exposed for tests and ground tools (pure functions of their inputs).
std::uint32_t check_altimeter(const FlightConfig& c, const FlightAltimeterSample& a);
std::uint32_t check_frame_pixels(const FlightConfig& c, const float* pixels);
std::uint32_t check_frame_sun(const FlightCameraFrame& f);

extern template InitStatus init<ArithF32>(GuidanceF32&, const FlightConfig&, const WeightBlobF32&,
                                          const TrnMapBlob*);
extern template InitStatus init<ArithQ15>(GuidanceQ15&, const FlightConfig&, const WeightBlobQ15&,
                                          const TrnMapBlob*);
extern template void reset<ArithF32>(GuidanceF32&);
extern template void reset<ArithQ15>(GuidanceQ15&);
extern template StepOutput step<ArithF32>(GuidanceF32&, const FlightCameraFrame*,
                                          const FlightAltimeterSample&, TimeUs);
extern template StepOutput step<ArithQ15>(GuidanceQ15&, const FlightCameraFrame*,
                                          const FlightAltimeterSample&, TimeUs);

}  // namespace pinpoint::flight

#include "bridge/flight_policy.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "bridge/flight_inputs.hpp"
#include "generated/shipped_weights.hpp"
#include "common/error.hpp"
#include "common/file.hpp"

namespace pinpoint {

FlightArith parse_flight_arith(const std::string& name) {
  if (name == "float") return FlightArith::kFloat;
  if (name == "fixed") return FlightArith::kFixed;
  throw InputError("--arith: unknown arithmetic '" + name + "' (known: float, fixed)");
}

std::string shipped_policy_name() { return flight::shipped::kName; }

std::shared_ptr<const FlightWeights> flight_weights(std::unique_ptr<flight::WeightBlobF32> f32,
                                                    const std::string& name) {
  auto probe = std::make_unique<flight::GuidanceF32>();
  const flight::InitStatus st = flight::init(*probe, flight::FlightConfig{}, *f32);
  if (st != flight::InitStatus::kOk) {
    std::string what = flight::to_string(st);
    if (st == flight::InitStatus::kBlobVersion) {
      what += " (" + std::to_string(f32->format_version) + ", expected " +
              std::to_string(flight::kWeightFormatVersion) + ")";
    }
    throw InputError(name + ": weights rejected by the flight module's init(): " + what);
  }
  auto w = std::make_shared<FlightWeights>();
  w->name = name;
  auto q15 = std::make_unique<flight::WeightBlobQ15>();
  flight::quantise_blob(*f32, *q15);
  w->f32 = std::move(f32);
  w->q15 = std::move(q15);
  return w;
}

std::string weight_blob_bytes(const flight::WeightBlobF32& blob) {
  return std::string(reinterpret_cast<const char*>(&blob), sizeof blob);
}

std::shared_ptr<const FlightWeights> read_weight_blob(const std::string& path) {
  return parse_weight_blob(read_file(path, "the weight blob"), path);
}

std::shared_ptr<const FlightWeights> parse_weight_blob(const std::string& bytes, const std::string& name) {
  if (bytes.size() != sizeof(flight::WeightBlobF32)) {
    throw InputError(name + ": not a float weight blob: " + std::to_string(bytes.size()) +
                     " bytes, a WeightBlobF32 has " + std::to_string(sizeof(flight::WeightBlobF32)));
  }
  auto f32 = std::make_unique<flight::WeightBlobF32>();
  std::memcpy(static_cast<void*>(f32.get()), bytes.data(), sizeof(flight::WeightBlobF32));
  return flight_weights(std::move(f32), name);
}

struct FlightPolicyGuidance::Impl {
  FlightArith arith;
  std::shared_ptr<const FlightWeights> weights;  // null: the shipped header
  flight::FlightConfig config;
  FlightFault fault;
  std::shared_ptr<const flight::TrnMapBlob> map;
  // With a fault: the instance's own copies of the weights, which the fault changes and
  // reset() restores.
  std::unique_ptr<flight::WeightBlobF32> own_f32;
  std::unique_ptr<flight::WeightBlobQ15> own_q15;
  int64_t scenario_id = 0;
  bool fault_done = false;
  flight::FlightCameraFrame frozen;  // frozen-frame: the frame it repeats
  flight::GuidanceF32 f32;
  flight::GuidanceQ15 q15;
  flight::link::SensorMsg sensor;
  flight::FlightCameraFrame frame;

  const flight::WeightBlobF32& source_f32() const { return weights ? *weights->f32 : flight::shipped::kWeightsF32; }
  const flight::WeightBlobQ15& source_q15() const { return weights ? *weights->q15 : flight::shipped::kWeightsQ15; }
  std::string name() const {
    return weights ? weights->name : std::string("shipped weights '") + flight::shipped::kName + "'";
  }
  // init() on the weights this instance flies; with a fault, on fresh copies of them.
  flight::InitStatus init() {
    if (fault.kind != FlightFaultKind::kNone) {
      if (!own_f32) own_f32 = std::make_unique<flight::WeightBlobF32>();
      if (!own_q15) own_q15 = std::make_unique<flight::WeightBlobQ15>();
      std::memcpy(static_cast<void*>(own_f32.get()), &source_f32(), sizeof(flight::WeightBlobF32));
      std::memcpy(static_cast<void*>(own_q15.get()), &source_q15(), sizeof(flight::WeightBlobQ15));
    }
    const flight::WeightBlobF32& wf = own_f32 ? *own_f32 : source_f32();
    const flight::WeightBlobQ15& wq = own_q15 ? *own_q15 : source_q15();
    return arith == FlightArith::kFixed ? flight::init(q15, config, wq, map.get())
                                        : flight::init(f32, config, wf, map.get());
  }
  void inject(double t_s, const flight::FlightCameraFrame*& in_frame);
};

// The fault, once its onset has come: the weights changed once; the frame replaced by the
// first one at or after the onset while the freeze lasts.
void FlightPolicyGuidance::Impl::inject(double t_s, const flight::FlightCameraFrame*& in_frame) {
  if (fault.kind == FlightFaultKind::kNone || t_s < fault.t_s) return;
  const bool first = !fault_done;
  fault_done = true;
  const bool fixed = arith == FlightArith::kFixed;
  if (first && fault.kind == FlightFaultKind::kWeightFlip) {
    auto* bytes =
        fixed ? reinterpret_cast<std::uint8_t*>(own_q15.get()) : reinterpret_cast<std::uint8_t*>(own_f32.get());
    const std::uint64_t n = fixed ? sizeof(flight::WeightBlobQ15) : sizeof(flight::WeightBlobF32);
    flip_bit(bytes, n, fault_bit(fault, scenario_id, n));
  }
  if (first && fault.kind == FlightFaultKind::kStuckThrust) {
    if (fixed)
      stick_thrust(*own_q15);
    else
      stick_thrust(*own_f32);
  }
  if (fault.kind == FlightFaultKind::kFrozenFrame && in_frame != nullptr && t_s < fault.t_s + fault.duration_s) {
    if (first) frozen = *in_frame;
    const flight::TimeUs stamp = in_frame->t_us;
    frame = frozen;
    frame.t_us = stamp;  // the camera's clock runs on
    in_frame = &frame;
  }
}

FlightPolicyGuidance::FlightPolicyGuidance(FlightArith arith, std::shared_ptr<const FlightWeights> weights,
                                           const flight::FlightConfig& config, const FlightFault& fault,
                                           std::shared_ptr<const flight::TrnMapBlob> map)
    : impl_(std::make_unique<Impl>()) {
  impl_->arith = arith;
  impl_->weights = std::move(weights);
  impl_->config = config;
  impl_->fault = fault;
  impl_->map = std::move(map);
  const flight::InitStatus st = impl_->init();
  if (st != flight::InitStatus::kOk) {
    throw InputError(impl_->name() + ": rejected by the flight module (" + flight::to_string(st) + ", init status " +
                     std::to_string(static_cast<unsigned>(st)) + ")");
  }
}

FlightPolicyGuidance::~FlightPolicyGuidance() = default;

void FlightPolicyGuidance::reset(const Scenario& scenario) {
  estimate_error_ = {};
  navigator_error_ = {};
  impl_->scenario_id = scenario.id;
  impl_->fault_done = false;
  if (impl_->fault.kind != FlightFaultKind::kNone) {
    // The fault changed the weights (or the scrub latched): fresh copies and init().
    (void)impl_->init();
  } else if (impl_->arith == FlightArith::kFixed) {
    flight::reset(impl_->q15);
  } else {
    flight::reset(impl_->f32);
  }
}

Vec3 FlightPolicyGuidance::command_n(const Observation& obs) {
  int64_t t_us = 0;
  observation_to_sensor(obs, impl_->sensor, &t_us);
  flight::FlightAltimeterSample alt{};
  const flight::FlightCameraFrame* frame = flight::link::step_inputs(impl_->sensor, impl_->frame, alt);
  impl_->inject(obs.t_s, frame);
  const flight::StepOutput o = impl_->arith == FlightArith::kFixed ? flight::step(impl_->q15, frame, alt, t_us)
                                                                   : flight::step(impl_->f32, frame, alt, t_us);
  last_status_ = o.status;
  if ((o.status & flight::kStatusEstimate) != 0) {
    const Vec3 r(o.estimate.r_m[0], o.estimate.r_m[1], o.estimate.r_m[2]);
    const Vec3 v(o.estimate.v_mps[0], o.estimate.v_mps[1], o.estimate.v_mps[2]);
    estimate_error_.valid = true;
    estimate_error_.pos_m = (r - obs.truth.r_m).norm();
    estimate_error_.vel_mps = (v - obs.truth.v_mps).norm();
  }
  if (impl_->config.monitor.enabled) {
    const flight::Navigator& n = impl_->arith == FlightArith::kFixed ? impl_->q15.monitor.nav : impl_->f32.monitor.nav;
    const Vec3 r(n.axis[0].r, n.axis[1].r, n.axis[2].r);
    const Vec3 v(n.axis[0].v, n.axis[1].v, n.axis[2].v);
    navigator_error_.valid = true;
    navigator_error_.pos_m = (r - obs.truth.r_m).norm();
    navigator_error_.vel_mps = (v - obs.truth.v_mps).norm();
  }
  return world_command(o.thrust_n);
}

AssuranceSwitch FlightPolicyGuidance::assurance_switch() const {
  AssuranceSwitch s;
  s.monitored = impl_->config.monitor.enabled;
  const flight::MonitorState& m = impl_->arith == FlightArith::kFixed ? impl_->q15.monitor : impl_->f32.monitor;
  if (s.monitored && m.latched != 0u) {
    s.step = m.switch_step;
    s.reason = monitor_reason_names(m.latched);
  }
  return s;
}

std::string monitor_reason_names(uint32_t bits) {
  std::string out;
  for (unsigned b = 0; b < flight::kMonitorReasonCount; ++b) {
    if ((bits & (1u << b)) == 0u) continue;
    if (!out.empty()) out += '+';
    out += flight::monitor_reason_name(b);
  }
  return out;
}

}  // namespace pinpoint

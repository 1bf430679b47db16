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
  flight::GuidanceF32 f32;
  flight::GuidanceQ15 q15;
  flight::link::SensorMsg sensor;
  flight::FlightCameraFrame frame;
};

FlightPolicyGuidance::FlightPolicyGuidance(FlightArith arith, std::shared_ptr<const FlightWeights> weights,
                                           const flight::FlightConfig& config)
    : impl_(std::make_unique<Impl>()) {
  impl_->arith = arith;
  impl_->weights = std::move(weights);
  const flight::WeightBlobF32& wf = impl_->weights ? *impl_->weights->f32 : flight::shipped::kWeightsF32;
  const flight::WeightBlobQ15& wq = impl_->weights ? *impl_->weights->q15 : flight::shipped::kWeightsQ15;
  const flight::InitStatus st =
      arith == FlightArith::kFixed ? flight::init(impl_->q15, config, wq) : flight::init(impl_->f32, config, wf);
  if (st != flight::InitStatus::kOk) {
    const std::string name =
        impl_->weights ? impl_->weights->name : std::string("shipped weights '") + flight::shipped::kName + "'";
    throw InputError(name + ": rejected by the flight module (" + flight::to_string(st) + ", init status " +
                     std::to_string(static_cast<unsigned>(st)) + ")");
  }
}

FlightPolicyGuidance::~FlightPolicyGuidance() = default;

void FlightPolicyGuidance::reset(const Scenario&) {
  estimate_error_ = {};
  if (impl_->arith == FlightArith::kFixed)
    flight::reset(impl_->q15);
  else
    flight::reset(impl_->f32);
}

Vec3 FlightPolicyGuidance::command_n(const Observation& obs) {
  int64_t t_us = 0;
  observation_to_sensor(obs, impl_->sensor, &t_us);
  flight::FlightAltimeterSample alt{};
  const flight::FlightCameraFrame* frame = flight::link::step_inputs(impl_->sensor, impl_->frame, alt);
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
  return world_command(o.thrust_n);
}

}  // namespace pinpoint

#include "flight_bridge.hpp"

#include <cmath>
#include <cstring>

#include "shipped_weights.hpp"
#include "sim/error.hpp"

namespace pinpoint {

FlightArith parse_flight_arith(const std::string& name) {
  if (name == "float") return FlightArith::kFloat;
  if (name == "fixed") return FlightArith::kFixed;
  throw InputError("--arith: unknown arithmetic '" + name + "' (known: float, fixed)");
}

void observation_to_sensor(const Observation& obs, flight::link::SensorMsg& out, int64_t* t_us) {
  *t_us = std::llround(obs.t_s * 1e6);
  out.frame_present = obs.camera.size == flight::kImageSize &&
                      obs.camera.pixels.size() == static_cast<size_t>(flight::kImagePixels);
  out.frame_t_us = std::llround(obs.camera.t_s * 1e6);
  out.image_size = static_cast<uint16_t>(flight::kImageSize);
  out.altimeter_valid = obs.altimeter.valid;
  out.altitude_m = static_cast<float>(obs.altimeter.altitude_m);
  out.vertical_velocity_mps = static_cast<float>(obs.altimeter.vz_mps);
  if (out.frame_present) {
    std::memcpy(out.pixels, obs.camera.pixels.data(), sizeof out.pixels);
  } else {
    std::memset(out.pixels, 0, sizeof out.pixels);
  }
}

std::string shipped_policy_name() { return flight::shipped::kName; }

struct FlightPolicyGuidance::Impl {
  FlightArith arith;
  flight::GuidanceF32 f32;
  flight::GuidanceQ15 q15;
  flight::link::SensorMsg sensor;
  flight::CameraFrame frame;
};

FlightPolicyGuidance::FlightPolicyGuidance(FlightArith arith) : impl_(std::make_unique<Impl>()) {
  impl_->arith = arith;
  const flight::Config config;
  const flight::InitStatus st = arith == FlightArith::kFixed ? flight::init(impl_->q15, config, flight::shipped::kWeightsQ15)
                                                             : flight::init(impl_->f32, config, flight::shipped::kWeightsF32);
  if (st != flight::InitStatus::kOk) {
    throw InputError(std::string("shipped weights '") + flight::shipped::kName + "' rejected by the flight module (init status " +
                     std::to_string(static_cast<unsigned>(st)) + ")");
  }
}

FlightPolicyGuidance::~FlightPolicyGuidance() = default;

void FlightPolicyGuidance::reset(const Scenario&) {
  if (impl_->arith == FlightArith::kFixed) flight::reset(impl_->q15);
  else flight::reset(impl_->f32);
}

Vec3 FlightPolicyGuidance::command_n(const Observation& obs) {
  int64_t t_us = 0;
  observation_to_sensor(obs, impl_->sensor, &t_us);
  const flight::AltimeterSample alt{impl_->sensor.altitude_m, impl_->sensor.vertical_velocity_mps, impl_->sensor.altimeter_valid};
  impl_->frame.t_us = impl_->sensor.frame_t_us;
  std::memcpy(impl_->frame.pixels, impl_->sensor.pixels, sizeof impl_->frame.pixels);
  const flight::CameraFrame* frame = impl_->sensor.frame_present ? &impl_->frame : nullptr;
  const flight::StepOutput o = impl_->arith == FlightArith::kFixed ? flight::step(impl_->q15, frame, alt, t_us)
                                                                   : flight::step(impl_->f32, frame, alt, t_us);
  last_status_ = o.status;
  return Vec3(o.thrust_n[0], o.thrust_n[1], o.thrust_n[2]);
}

}  // namespace pinpoint

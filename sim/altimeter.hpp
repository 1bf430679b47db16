// Radar altimeter: altitude above the ground straight below (a vertical ray against the
// Surface) and vertical velocity, each with white Gaussian noise; invalid beyond range.
#pragma once
#include "sim/config.hpp"
#include "sim/sensor.hpp"

namespace pinpoint {

class RadarAltimeter final : public Sensor {
 public:
  explicit RadarAltimeter(const AltimeterParams& p) : p_(p) {}
  void measure(const SensorContext& ctx, Rng& rng, Observation& obs) override;

 private:
  AltimeterParams p_;
};

}  // namespace pinpoint

// Radar altimeter: altitude above the ground straight below (a vertical ray against the
// Surface) and vertical velocity, each with white Gaussian noise; invalid beyond range.
// Altitude errors: a constant scale factor (bias_frac), and per episode (the operating
// envelope, drawn in reset() only when it varies) a scale factor and an offset.
#pragma once
#include "sim/config.hpp"
#include "sim/sensor.hpp"

namespace pinpoint {

class RadarAltimeter final : public Sensor {
 public:
  explicit RadarAltimeter(const AltimeterParams& p, const EnvelopeParams& envelope = {}) : p_(p), env_(envelope) {}
  void reset(Rng& rng) override;
  void measure(const SensorContext& ctx, Rng& rng, Observation& obs) override;
  double episode_scale() const { return scale_; }
  double episode_offset_m() const { return offset_m_; }

 private:
  AltimeterParams p_;
  EnvelopeParams env_;
  double scale_ = 1.0;     // altitude x this ...
  double offset_m_ = 0.0;  // ... + this
};

}  // namespace pinpoint

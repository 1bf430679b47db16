// Pluggable sensors: each fills its part of the Observation from the true state.
// The environment owns one instance per sensor; noise comes from the episode's Rng.
#pragma once
#include "sim/dynamics.hpp"
#include "sim/observation.hpp"
#include "common/rng.hpp"
#include "sim/surface.hpp"

namespace pinpoint {

struct SensorContext {
  const State& state;
  double t_s;
  const Surface& surface;
};

class Sensor {
 public:
  virtual ~Sensor() = default;
  // Start of an episode: clear any internal state and draw the episode's conditions
  // (the operating envelope) from the episode's Rng, before the first measure().
  virtual void reset(Rng& /*rng*/) {}
  virtual void measure(const SensorContext& ctx, Rng& rng, Observation& obs) = 0;
};

}  // namespace pinpoint

// tests/sample_observations.hpp - world observations for the tests of what converts them
// (bridge/flight_inputs, the in-process flight policy, ground/train/obs_adapter).
#pragma once

#include <cstddef>

#include "pinpoint/flight/shapes.hpp"
#include "sim/observation.hpp"

namespace pinpoint::test {

// A mid-descent observation with true state; pixels i / N² when `with_frame`.
inline Observation sample_obs(bool with_frame) {
  constexpr int kPixels = flight::kImagePixels;
  Observation o;
  o.t_s = 1.2;
  o.altimeter = {3210.123456789, -24.987654321, true};
  o.truth.r_m = Vec3(1600.5, -20.25, 2300.125);
  o.truth.v_mps = Vec3(-90.0, 3.5, -25.0);
  o.truth.m_kg = 1490.5;
  if (with_frame) {
    o.camera.size = flight::kImageSize;
    o.camera.pixels.resize(kPixels);
    for (int i = 0; i < kPixels; ++i) o.camera.pixels[static_cast<std::size_t>(i)] = static_cast<float>(i) / kPixels;
  }
  return o;
}

// An observation at time t with a frame exposed at t (pixels with contrast) when `with_frame`.
inline Observation observation(double t, bool with_frame) {
  Observation o;
  o.t_s = t;
  o.altimeter = {3300.123456789, -25.5, true};
  if (with_frame) {
    o.camera.size = flight::kImageSize;
    o.camera.t_s = t;
    o.camera.pixels.resize(flight::kImagePixels);
    for (int i = 0; i < flight::kImagePixels; ++i) {
      o.camera.pixels[static_cast<std::size_t>(i)] = 0.2f + 0.5f * static_cast<float>(i % 7) / 7.0f;
    }
  }
  return o;
}

}  // namespace pinpoint::test

// pinpoint/flight/thrust.hpp - network action -> thrust command (shared with the trainer).
//
// T_i = Tmax * clamp(a_i, -1, 1) for each axis i of the target frame (x downrange,
// y crossrange, z up); then, if ||T|| > Tmax, T is scaled onto the sphere of radius
// Tmax * (1 - 2^-20) (the margin absorbs the float rounding of the components, so that
// ||T|| <= Tmax holds exactly after rounding). The norm is computed in double with a
// fixed five-step Newton square root (no libm; identical on every IEEE target).
// A non-finite action component maps to 0 and sets `nonfinite`.
#pragma once

namespace pinpoint::flight {

struct ThrustCommand {
  float thrust_n[3];
  bool saturated;  // an axis was clamped or the norm was limited
  bool nonfinite;  // an action component was NaN/Inf (mapped to 0)
};

// sqrt(r) for r in [1, 3] (the range of ||T||^2 / Tmax^2 when norm saturation applies):
// Newton from (1 + r) / 2, five steps: error below 1e-17.
constexpr double sqrt_1_to_3(double r) {
  double y = 0.5 * (1.0 + r);
  for (int i = 0; i < 5; ++i) {
    y = 0.5 * (y + r / y);
  }
  return y;
}

constexpr ThrustCommand action_to_thrust(const float action[3], float tmax_n) {
  ThrustCommand c{{0.0f, 0.0f, 0.0f}, false, false};
  double t[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    float a = action[i];
    if (!(a == a) || a > 3.0e38f || a < -3.0e38f) {
      c.nonfinite = true;
      a = 0.0f;
    }
    if (a > 1.0f) {
      a = 1.0f;
      c.saturated = true;
    }
    if (a < -1.0f) {
      a = -1.0f;
      c.saturated = true;
    }
    t[i] = static_cast<double>(tmax_n) * static_cast<double>(a);
  }
  const auto tmax = static_cast<double>(tmax_n);
  const double n2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
  if (n2 > tmax * tmax) {
    const double s = (1.0 - 1.0 / 1048576.0) / sqrt_1_to_3(n2 / (tmax * tmax));
    for (double& v : t) {
      v = v * s;
    }
    c.saturated = true;
  }
  for (int i = 0; i < 3; ++i) {
    c.thrust_n[i] = static_cast<float>(t[i]);
  }
  return c;
}

}  // namespace pinpoint::flight

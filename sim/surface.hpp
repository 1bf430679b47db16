// The ground under the lander, as seen by the sensors. Heights are z coordinates in the
// target frame (the target point sits TargetParams::height_above_ground_m above the
// ground, so flat ground is the plane z = -height_above_ground_m). Implementations are
// read-only after construction and shared between threads.
#pragma once

namespace pinpoint {

class Surface {
 public:
  virtual ~Surface() = default;
  // Ground z [m, target frame] straight below (x_m, y_m).
  virtual double ground_z_m(double x_m, double y_m) const = 0;
};

class FlatSurface final : public Surface {
 public:
  explicit FlatSurface(double ground_z_m) : z_m_(ground_z_m) {}
  double ground_z_m(double, double) const override { return z_m_; }

 private:
  double z_m_;
};

}  // namespace pinpoint

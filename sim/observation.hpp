// What the sensors deliver at one guidance step, plus the true state for the modes
// that may use it (the ZEM/ZEV baseline, the trainer's critic and its `state` mode).
#pragma once
#include <cstdint>
#include <vector>

#include "sim/vec.hpp"

namespace pinpoint {

struct AltimeterSample {
  double altitude_m = 0.0;  // above the ground straight below
  double vz_mps = 0.0;      // vertical velocity (z up)
  bool valid = false;
};

// Camera frame: size x size pixels, row-major, values in [0, 1]; row 0 is the image top
// (+y of the target frame), column 0 the image left (-x). Empty without a camera.
struct CameraFrame {
  int size = 0;
  std::vector<float> pixels;
  double t_s = 0.0;  // time stamp of the exposure
  // Unit vector to the sun (target frame, z up) that lit this frame: what flight software
  // knows from its ephemeris and clock. Zero without a camera.
  Vec3 sun_dir = Vec3::Zero();
};

struct Truth {
  Vec3 r_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  double m_kg = 0.0;
  Vec3 gravity_mps2 = Vec3::Zero();
};

struct Observation {
  double t_s = 0.0;
  AltimeterSample altimeter;
  CameraFrame camera;
  Truth truth;
};

}  // namespace pinpoint

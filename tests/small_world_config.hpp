// A small world for tests that build real terrain and a camera: a low start over a small
// box, 4 m posts, so that its terrain builds in well under a second.
#pragma once
#include "sim/config.hpp"

namespace test_support {

inline pinpoint::Config small_world_config() {
  pinpoint::Config c;
  c.initial.r_min_m = pinpoint::Vec3(150, -20, 200);
  c.initial.r_max_m = pinpoint::Vec3(200, 20, 250);
  c.initial.v_min_mps = pinpoint::Vec3(-10, -3, -5);
  c.initial.v_max_mps = pinpoint::Vec3(-8, 3, -3);
  c.target.height_above_ground_m = 100;
  c.terrain.post_m = 4.0;
  return c;
}

}  // namespace test_support

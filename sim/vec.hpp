// Vector types of the simulator. Frame convention (all of sim/): the target-centred
// orthonormal frame of spec §1, x downrange, y crossrange, z up, origin at the target;
// SI units throughout, and names carry them (r_m, v_mps, thrust_n).
#pragma once
#include <Eigen/Core>

namespace pinpoint {
using Vec3 = Eigen::Vector3d;
}  // namespace pinpoint

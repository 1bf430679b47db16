// The flight module's terrain-relative navigation map (flight/trn.hpp) from the ground's
// reference map: the same pixels (nadir radiance, the camera's photometry and sun) on
// four levels from 16 m, quantised to 8 bits, with the levels' mean terrain heights.
// Each level covers the region the descents can see (the initial-condition box and the
// target, widened by the half footprint at the highest start and the prior's search
// margin); a level whose region exceeds the blob's capacity keeps the square around the
// target that fits (the finest level: the last kilometres of the descent).
#pragma once
#include <memory>

#include "nav/reference_map.hpp"
#include "pinpoint/flight/trn.hpp"
#include "sim/config.hpp"

namespace pinpoint::nav {

struct FlightMapParams {
  double finest_res_m = 16.0;  // the finest level's pixel (a power-of-two multiple of the post)
  int max_side_px = 192;       // a level wider than this keeps a square of this side
  double margin_m = 500.0;     // beyond the half footprint: the prior's 3-sigma search
};

// Throws InputError when the reference map has no level at finest_res_m or the region
// does not fit the blob.
std::unique_ptr<flight::TrnMapBlob> build_flight_map(const ReferenceMap& map, const Config& c,
                                                     const FlightMapParams& p = {});

}  // namespace pinpoint::nav

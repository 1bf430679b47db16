// The embedded default ground: a seeded procedural lunar terrain.
//  - craters with a lunar-like cumulative size-frequency distribution
//    N(>D) = K D^-2 per m^2 (the equilibrium slope of small lunar craters), diameters
//    from 4 posts to crater_max_diameter_m; each crater has an age in [0, 1): the oldest
//    are laid down first and are degraded (shallower, softened rim, no ejecta), the fresh
//    ones overprint them with a parabolic bowl (depth 0.2 D), a raised rim (0.04 D) and
//    an ejecta blanket falling off as (r/R)^-3 out to 3 R;
//  - multi-scale roughness: value noise summed over octaves from 2 km down to 2 posts
//    with amplitude proportional to wavelength^0.85 (self-affine, Hurst 0.85);
//  - optional boulders (ejecta blocks of 1-4 m around fresh craters) and albedo variation
//    (bright ejecta of fresh craters).
// The result depends only on the parameters and the seed (own hashing, no <random>).
#pragma once
#include <cstdint>

#include "sim/config.hpp"
#include "sim/terrain/height_field.hpp"

namespace pinpoint {

// Horizontal extent of a terrain, target frame [m].
struct Extent {
  double x_min_m, x_max_m, y_min_m, y_max_m;
};

// The region every camera footprint of the initial-condition box can see: the footprint
// half-width at the highest start (r_max.z + target height + 100 m of relief allowance)
// around the box, which is extended to contain the target (the lander flies there),
// plus terrain.margin_m on every side.
Extent required_extent(const Config& config);

struct ProceduralStats {
  int craters = 0;
  int boulders = 0;
};

// Generates the terrain over `extent` with the given post spacing; ground level (mean
// height) at base_z_m.
HeightField generate_lunar_terrain(const TerrainParams& p, const Extent& extent, double base_z_m,
                                   ProceduralStats* stats = nullptr);

}  // namespace pinpoint

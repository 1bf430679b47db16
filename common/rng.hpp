// The one random generator of the simulator: xoshiro256** seeded through splitmix64.
// Our own distributions (not <random>'s, whose results differ between standard
// libraries) so that the same seed gives the same bits on every platform. Every draw
// comes from an Rng owned by the caller; episodes derive their own streams with
// derive_seed() so results do not depend on thread scheduling.
#pragma once
#include <cstdint>

namespace pinpoint {

// splitmix64 finaliser: a bijective mix of 64 bits.
uint64_t splitmix64(uint64_t x);

// Seed of stream `stream` under master seed `seed` (independent, reproducible).
uint64_t derive_seed(uint64_t seed, uint64_t stream);

class Rng {
 public:
  explicit Rng(uint64_t seed);
  uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi);
  // Uniform integer in [0, n), n > 0 (Lemire's method without bias).
  uint64_t uniform_index(uint64_t n);
  // Standard normal (Box-Muller, both values used).
  double normal();

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pinpoint

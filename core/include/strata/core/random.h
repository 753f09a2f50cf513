// Rng: the seeded random engine every random choice in Strata takes explicitly.
//
// The engine (mt19937_64) and the transforms to uniform and normal numbers are all defined here, not by the
// standard library's distributions, so the same seed gives the same numbers with any compiler.
#pragma once

#include <cstdint>
#include <random>

#include "strata/core/types.h"

namespace strata {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t next() { return engine_(); }
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n); n > 0.
  std::uint64_t index(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * static_cast<double>(n)); }
  // Standard normal (Box-Muller).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // The draws are sequenced, z first (a constructor's arguments are evaluated in an order the compiler chooses:
  // GCC's, right to left, is kept, so that clang builds draw the same numbers).
  Vector3 normal3(double sigma) {
    const double z = normal(0, sigma), y = normal(0, sigma), x = normal(0, sigma);
    return Vector3(x, y, z);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// SplitMix64 (Steele, Lea and Flood 2014): a well-mixed 64-bit word from any 64-bit value, with no state. For
// random choices that must follow from a key alone (a query's restart r), where seeding an engine per draw would
// cost more than the draw.
inline std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace strata

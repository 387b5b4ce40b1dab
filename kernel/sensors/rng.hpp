// Deterministic pseudo-random numbers for observation errors: SplitMix64 (Steele, Lea and
// Flood 2014) and Box-Muller normals. The generator state is simulation state (hashed), so a
// replay draws the same errors. No allocation, no global state.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "kernel/state_hash.hpp"

namespace keel::kernel::sensors {

class Rng {
 public:
  explicit Rng(uint64_t seed = 1) noexcept : s_(seed) {}
  static constexpr uint64_t kGamma = 0x9e3779b97f4a7c15ULL;
  uint64_t next() noexcept {
    uint64_t z = (s_ += kGamma);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Skips n draws of next(): the state is a counter (s += gamma per draw), so this leaves it
  // exactly where n calls would (normal() is two draws).
  void discard(uint64_t n) noexcept { s_ += n * kGamma; }
  // Uniform in (0, 1).
  double uniform() noexcept { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  // Standard normal.
  double normal() noexcept {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  void hash_state(StateHasher& h) const noexcept { h.u64(s_); }

 private:
  uint64_t s_;
};

}  // namespace keel::kernel::sensors

#pragma once

#include <cstdint>

namespace wiper::test {

/// Deterministic pseudo-random numbers for tests (Marsaglia's xorshift32): the same sequence
/// on every platform, host and target, for a given seed.
struct Xorshift32 {
  std::uint32_t state;

  std::uint32_t next_bits() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(next_bits()) / 4294967296.0; }
  /// Uniform in [−1, 1).
  double signed_unit() { return static_cast<double>(next_bits()) / 2147483648.0 - 1.0; }
  /// Uniform in [0, 1), computed in float (24 bits).
  float unit_float() { return static_cast<float>(next_bits() >> 8) / 16777216.0f; }
};

}  // namespace wiper::test

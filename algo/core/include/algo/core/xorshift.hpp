#pragma once

#include <cstdint>

namespace wiper {

/// Deterministic pseudo-random numbers (Marsaglia's xorshift32): the same sequence on every
/// platform, host and target, for a given seed. The state must not be 0 (from_seed sees to it).
struct Xorshift32 {
  std::uint32_t state;

  /// Any seed, 0 included, mapped to a non-zero state.
  static Xorshift32 from_seed(std::uint32_t seed) {
    const std::uint32_t mixed = seed * 2654435761u + 0x9E3779B9u;
    return Xorshift32{mixed != 0 ? mixed : 0x6D2B79F5u};
  }

  std::uint32_t next_bits() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  }
  /// Uniform in [0, n) for n >= 1 (multiply-shift: no division, bias below n / 2³²).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>((static_cast<std::uint64_t>(next_bits()) * n) >> 32);
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(next_bits()) / 4294967296.0; }
  /// Uniform in [−1, 1).
  double signed_unit() { return static_cast<double>(next_bits()) / 2147483648.0 - 1.0; }
  /// Uniform in [0, 1), computed in float (24 bits).
  float unit_float() { return static_cast<float>(next_bits() >> 8) / 16777216.0f; }
};

}  // namespace wiper

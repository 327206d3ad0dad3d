#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace wiper::fuzz {

/// The fuzz input read front to back; past its end every read gives zeros, so any length is a
/// complete input.
struct FuzzInput {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t at = 0;

  bool more() const { return at < size; }
  std::size_t left() const { return size - at; }
  std::uint8_t byte() { return at < size ? data[at++] : 0; }
  /// Any 32-bit pattern: NaN, infinities and subnormals included.
  float raw_float() {
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      bits |= static_cast<std::uint32_t>(byte()) << (8 * k);
    }
    float value = 0.0f;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  float unit() { return static_cast<float>(byte()) / 255.0f; }  ///< 0 … 1 in 256 steps
};

}  // namespace wiper::fuzz

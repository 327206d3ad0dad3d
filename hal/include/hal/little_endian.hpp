#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace wiper::hal {

/// A word in little-endian byte order from the core's order, and back (its own inverse).
template <typename Word>
constexpr Word little_endian(Word v) {
  if constexpr (std::endian::native == std::endian::little) {
    return v;
  } else {
    Word swapped = 0;
    for (std::size_t i = 0; i < sizeof v; ++i) {
      swapped = static_cast<Word>(swapped << 8 | ((v >> (8 * i)) & 0xFFu));
    }
    return swapped;
  }
}

/// Little-endian writer over a byte span, for wire frames and flash records. A word goes by one
/// memcpy (a single unaligned store on a little-endian Cortex-M), byte-swapped first on a
/// big-endian core. The caller has checked that the span is long enough.
class LittleEndianWriter {
 public:
  explicit LittleEndianWriter(std::span<std::byte> out, std::size_t at = 0)
      : out_(out.data()), at_(at) {}
  void u8(std::uint8_t v) { out_[at_++] = std::byte{v}; }
  void u16(std::uint16_t v) { put(little_endian(v)); }
  void u32(std::uint32_t v) { put(little_endian(v)); }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  /// IEEE-754 binary32 bits (flash records; the bus carries fixed point only).
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  std::size_t at() const { return at_; }

 private:
  template <typename Word>
  void put(Word v) {
    std::memcpy(out_ + at_, &v, sizeof v);
    at_ += sizeof v;
  }

  std::byte* out_;
  std::size_t at_;
};

/// The reader matching LittleEndianWriter; the caller has checked the length.
class LittleEndianReader {
 public:
  explicit LittleEndianReader(std::span<const std::byte> in, std::size_t at = 0)
      : in_(in.data()), at_(at) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(in_[at_++]); }
  std::uint16_t u16() { return little_endian(get<std::uint16_t>()); }
  std::uint32_t u32() { return little_endian(get<std::uint32_t>()); }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() { return std::bit_cast<float>(u32()); }
  std::size_t at() const { return at_; }

 private:
  template <typename Word>
  Word get() {
    Word v;
    std::memcpy(&v, in_ + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }

  const std::byte* in_;
  std::size_t at_;
};

}  // namespace wiper::hal

#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace wiper::hal {

/// Little-endian writer over a byte span, for wire frames and flash records. Bytes are
/// assembled by shifts whatever the core's byte order (compilers merge them into single stores
/// on little-endian cores). The caller has checked that the span is long enough.
class LittleEndianWriter {
 public:
  explicit LittleEndianWriter(std::span<std::byte> out, std::size_t at = 0)
      : out_(out.data()), at_(at) {}
  void u8(std::uint8_t v) { out_[at_++] = std::byte{v}; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  /// IEEE-754 binary32 bits (flash records; the bus carries fixed point only).
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  std::size_t at() const { return at_; }

 private:
  std::byte* out_;
  std::size_t at_;
};

/// The reader matching LittleEndianWriter; the caller has checked the length.
class LittleEndianReader {
 public:
  explicit LittleEndianReader(std::span<const std::byte> in, std::size_t at = 0)
      : in_(in.data()), at_(at) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(in_[at_++]); }
  std::uint16_t u16() {
    const std::uint16_t low = u8();
    return static_cast<std::uint16_t>(low | static_cast<std::uint16_t>(u8()) << 8);
  }
  std::uint32_t u32() {
    const std::uint32_t low = u16();
    return low | static_cast<std::uint32_t>(u16()) << 16;
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() { return std::bit_cast<float>(u32()); }
  std::size_t at() const { return at_; }

 private:
  const std::byte* in_;
  std::size_t at_;
};

}  // namespace wiper::hal

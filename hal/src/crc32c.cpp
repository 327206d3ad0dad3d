#include "hal/bus/crc32c.hpp"

#include <array>

#include "hal/little_endian.hpp"

namespace wiper::hal {
namespace {

// Slicing by 4: table[k][b] is the CRC of byte b followed by k zero bytes, so four bytes are
// folded in one step (4 KiB of tables in flash). The four bytes come in one little-endian
// word load (LittleEndianReader) (unaligned loads are fine on the Cortex-M3/M4/M7): about 4
// instructions a byte on a Cortex-M4, against 7 with the bytes loaded one by one.
constexpr std::array<std::array<std::uint32_t, 256>, 4> make_tables() {
  std::array<std::array<std::uint32_t, 256>, 4> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) {
      c = (c & 1u) != 0 ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    }
    table[0][i] = c;
  }
  for (std::uint32_t i = 0; i < 256; ++i) {
    for (std::size_t k = 1; k < 4; ++k) {
      table[k][i] = (table[k - 1][i] >> 8) ^ table[0][table[k - 1][i] & 0xFFu];
    }
  }
  return table;
}

constexpr auto kTables = make_tables();

std::uint32_t byte_at(std::span<const std::byte> bytes, std::size_t i) {
  return static_cast<std::uint32_t>(bytes[i]);
}

}  // namespace

std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t previous) {
  std::uint32_t crc = previous ^ 0xFFFFFFFFu;
  std::size_t i = 0;
  LittleEndianReader words(bytes);
  for (; i + 4 <= bytes.size(); i += 4) {
    crc ^= words.u32();
    crc = kTables[3][crc & 0xFFu] ^ kTables[2][(crc >> 8) & 0xFFu] ^
          kTables[1][(crc >> 16) & 0xFFu] ^ kTables[0][crc >> 24];
  }
  for (; i < bytes.size(); ++i) {
    crc = kTables[0][(crc ^ byte_at(bytes, i)) & 0xFFu] ^ (crc >> 8);
  }
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace wiper::hal

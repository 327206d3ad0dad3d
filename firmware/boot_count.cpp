#include "boot_count.hpp"

#include <array>

#include "hal/bus/crc32c.hpp"
#include "hal/little_endian.hpp"

namespace wiper::firmware {
namespace {

constexpr std::uint32_t kMagic = 0x544F4257u;  // "WBOT" little-endian

}  // namespace

std::uint32_t count_boot(std::span<std::byte> memory) {
  if (memory.size() < kBootCountBytes) {
    return 1;
  }
  const std::span<std::byte> block = memory.first(kBootCountBytes);
  const std::uint32_t magic = hal::LittleEndianReader(block).u32();
  const std::uint32_t before = hal::LittleEndianReader(block, 4).u32();
  const std::uint32_t crc = hal::LittleEndianReader(block, 8).u32();
  const bool valid = magic == kMagic && crc == hal::crc32c(block.first(8)) && before != 0;
  std::uint32_t boot = valid ? before + 1 : 1;
  if (boot == 0) {
    boot = 1;  // (after 2^32 - 1 warm resets)
  }
  std::array<std::byte, kBootCountBytes> written{};
  hal::LittleEndianWriter w(written);
  w.u32(kMagic);
  w.u32(boot);
  w.u32(hal::crc32c(std::span(written).first(8)));
  for (std::size_t k = 0; k < kBootCountBytes; ++k) {
    block[k] = written[k];
  }
  return boot;
}

}  // namespace wiper::firmware

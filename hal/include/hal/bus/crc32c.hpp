#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace wiper::hal {

/// CRC-32C (Castagnoli): polynomial 0x1EDC6F41 reflected (0x82F63B78), init and final xor
/// 0xFFFFFFFF; check value 0xE3069283 over "123456789". Table-driven, four bytes per step (4 KiB
/// of tables in flash). Chains: crc32c(b, crc32c(a)) is the CRC of a followed by b, so long
/// data (a flash record) is checked piece by piece.
std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t previous = 0);

}  // namespace wiper::hal

#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace wiper::hal {

/// CRC-32C (Castagnoli): polynomial 0x1EDC6F41 reflected (0x82F63B78), init and final xor
/// 0xFFFFFFFF; check value 0xE3069283 over "123456789". Table-driven, one byte per step (a
/// 1 KiB table in flash).
std::uint32_t crc32c(std::span<const std::byte> bytes);

}  // namespace wiper::hal

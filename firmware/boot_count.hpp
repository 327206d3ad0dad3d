#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace wiper::firmware {

/// Counts the boots since the last power-on in retained RAM (board::retained_memory()), framed
/// by a magic word and a CRC-32C: 1 when the memory holds no valid count (power-on, a board
/// without retained RAM: `memory` shorter than kBootCountBytes), the count before plus one
/// after a warm reset (the watchdog's, a system reset), which it writes back. The bus session
/// (docs/bus-protocol.md) is this number, so the arm, which drops frames of the session it
/// knows that are not newer than the last, takes the board back after a reset.
inline constexpr std::size_t kBootCountBytes = 12;
std::uint32_t count_boot(std::span<std::byte> memory);

}  // namespace wiper::firmware

#pragma once

#include <cstdint>

#include "clocks.hpp"
#include "flash_bank2.hpp"
#include "usart.hpp"

// What this board's own images (the bench self-test) see beyond board/board.hpp: the drivers
// behind the generic interfaces, after init().

namespace wiper::board::stm32h743 {

/// The clock tree init() started, with the step that failed, if one did.
const Clocks& running_clocks();
/// USART1, the joint bus (board::serial()), for its counters.
const Usart& bus_usart();
/// Flash bank 2 (board::storage()).
FlashBank2& flash_bank2();

/// Turns on a peripheral's clock (`bits` in an RCC enable register) and waits until it has taken
/// effect (the read back).
void enable_clock(std::uintptr_t enable_register, std::uint32_t bits);

/// One pin to an alternate function, high speed, with a pull-up (a receive line idles high).
void route_pin(std::uintptr_t port, std::uint32_t pin, std::uint32_t function);

}  // namespace wiper::board::stm32h743

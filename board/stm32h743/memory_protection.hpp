#pragma once

namespace wiper::board::stm32h743 {

/// Sets the MPU to this board's memory map before the caches come on (issue 21): no access
/// wherever nothing is (so no speculative M7 read reaches reserved space or an unused RAM),
/// flash bank 1 read-only code through the cache, bank 2 (the records) device memory, never
/// cached or read ahead, the DTCM and AXI SRAM data only, the peripherals device memory, and
/// the stack's guard. False if a region did not take; the MPU is then left off.
bool protect_memory();

}  // namespace wiper::board::stm32h743

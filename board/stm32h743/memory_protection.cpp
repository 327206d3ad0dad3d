#include "memory_protection.hpp"

#include <array>
#include <cstdint>

#include "mpu.hpp"
#include "stm32h743_registers.hpp"

namespace wiper::board::stm32h743 {
namespace {

using cortex_m::mpu::Access;
using cortex_m::mpu::Memory;
using cortex_m::mpu::Region;

constexpr std::uintptr_t kDtcm = 0x20000000u;
constexpr std::uintptr_t kAxiSram = 0x24000000u;
constexpr std::uintptr_t kPeripherals = 0x40000000u;  // APB1 to AHB4 and the AXI's GPV

// Lowest number first; where regions overlap the higher number decides (ARMv7-M B3.5.1), and
// mpu::enable_with_stack_guard() puts the guard above them all. The Private Peripheral Bus
// (SysTick, NVIC, SCB, the MPU itself) is never subject to the MPU.
constexpr std::array<Region, 6> kRegions{{
    {0x00000000u, 32, Access::none, Memory::strongly_ordered, false},  // everything else
    {kFlashBank1, 20, Access::read_only, Memory::normal_write_through, true},
    // The records (board::storage()): never cached, and device memory is never read ahead, so
    // no read but the driver's own meets a word a power cut left with a bad ECC.
    {kFlashBank2, 20, Access::read_write, Memory::device, false},
    {kDtcm, 17, Access::read_write, Memory::normal_uncached, false},  // 128 KiB, not cached anyway
    {kAxiSram, 19, Access::read_write, Memory::normal_write_back, false},  // 512 KiB
    {kPeripherals, 29, Access::read_write, Memory::device, false},
}};

}  // namespace

bool protect_memory() {
  for (std::uint32_t number = 0; number < kRegions.size(); ++number) {
    if (!cortex_m::mpu::set_region(number, kRegions[number])) {
      return false;
    }
  }
  return cortex_m::mpu::enable_with_stack_guard();
}

}  // namespace wiper::board::stm32h743

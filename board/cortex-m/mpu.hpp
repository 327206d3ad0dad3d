#pragma once

#include <cstdint>

// The memory protection unit (ARMv7-M ARM B3.5, PMSAv7): the stack guard every Cortex-M board
// sets, and the regions a board adds to describe its own memory map (the stm32h743's).

namespace wiper::board::cortex_m::mpu {

/// MPU_RASR.AP, for privileged code (all of this firmware's).
enum class Access : std::uint32_t {
  none = 0b000u << 24,
  read_write = 0b011u << 24,
  read_only = 0b110u << 24,
};

/// MPU_RASR's TEX, C and B (B3.5.8, Table B3-13), not shareable.
enum class Memory : std::uint32_t {
  strongly_ordered = 0u,
  device = 1u << 16,                                         // TEX 000, C 0, B 1
  normal_write_through = 1u << 17,                           // TEX 000, C 1, B 0
  normal_uncached = 1u << 19,                                // TEX 001, C 0, B 0
  normal_write_back = (1u << 19) | (1u << 17) | (1u << 16),  // TEX 001, C 1, B 1: allocates
};

struct Region {
  std::uintptr_t base;      ///< aligned to the region's size
  std::uint32_t size_log2;  ///< 5 (32 bytes) to 32 (the whole address space)
  Access access;
  Memory memory;
  bool executable;
};

/// The data regions the core implements (MPU_TYPE.DREGION; 0: no MPU).
std::uint32_t region_count();

/// Programs region `number`; the highest-numbered region that holds an address decides it.
/// False, with nothing written, if the region does not exist, the size is out of range or the
/// base is not aligned to it.
bool set_region(std::uint32_t number, const Region& region);

/// Makes the stack's guard (board/cortex-m/sections.ld) no-access in the last region, so no
/// other region overrides it, and turns the MPU on, with the default memory map wherever the
/// board set no region. HFNMIENA stays 0: the MPU is off in the HardFault handler, so the
/// HardFault a push into the guard escalates to can still push its frame there and report.
/// False, with the MPU untouched, if the core has none.
bool enable_with_stack_guard();

/// The guard's size if the MPU is on and holds it (read from the MPU itself), else 0.
std::uint32_t stack_guard_bytes();

}  // namespace wiper::board::cortex_m::mpu

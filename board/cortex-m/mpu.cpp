#include "mpu.hpp"

#include "cortex_m_registers.hpp"

// Symbols from board/cortex-m/sections.ld.
extern "C" {
extern std::uint32_t __stack_guard_start;
extern std::uint32_t __stack_guard_end;
}

namespace wiper::board::cortex_m::mpu {
namespace {

constexpr std::uint32_t kRasrEnable = 1u << 0;
constexpr std::uint32_t kRasrExecuteNever = 1u << 28;
constexpr std::uint32_t kRasrAccessMask = 0b111u << 24;
constexpr std::uint32_t kMinimumSizeLog2 = 5;
constexpr std::uint32_t kMaximumSizeLog2 = 32;

void barrier() {
  asm volatile("dsb\n\tisb" ::: "memory");
}

std::uint32_t address_of(const std::uint32_t* symbol) {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(symbol));
}

// The guard's size as a power of two, or 0 if sections.ld gave it a size or alignment the MPU
// cannot hold.
std::uint32_t guard_size_log2() {
  const std::uint32_t size = address_of(&__stack_guard_end) - address_of(&__stack_guard_start);
  for (std::uint32_t log2 = kMinimumSizeLog2; log2 < kMaximumSizeLog2; ++log2) {
    if (size == (1u << log2)) {
      return log2;
    }
  }
  return 0;
}

}  // namespace

std::uint32_t region_count() {
  return (reg(kMpuType) >> 8) & 0xFFu;
}

bool set_region(std::uint32_t number, const Region& region) {
  if (number >= region_count() || region.size_log2 < kMinimumSizeLog2 ||
      region.size_log2 > kMaximumSizeLog2) {
    return false;
  }
  const std::uint64_t size = std::uint64_t{1} << region.size_log2;
  if (region.base % size != 0) {
    return false;
  }
  reg(kMpuRnr) = number;
  reg(kMpuRbar) = static_cast<std::uint32_t>(region.base);
  reg(kMpuRasr) =
      (region.executable ? 0u : kRasrExecuteNever) | static_cast<std::uint32_t>(region.access) |
      static_cast<std::uint32_t>(region.memory) | ((region.size_log2 - 1u) << 1) | kRasrEnable;
  return true;
}

bool enable_with_stack_guard() {
  const std::uint32_t regions = region_count();
  const std::uint32_t size_log2 = guard_size_log2();
  if (regions == 0 || size_log2 == 0) {
    return false;
  }
  const Region guard{address_of(&__stack_guard_start), size_log2, Access::none,
                     Memory::normal_uncached, false};
  if (!set_region(regions - 1u, guard)) {
    return false;
  }
  barrier();
  reg(kMpuCtrl) = kMpuCtrlEnable | kMpuCtrlPrivDefEna;
  barrier();
  return true;
}

std::uint32_t stack_guard_bytes() {
  const std::uint32_t regions = region_count();
  if (regions == 0 || (reg(kMpuCtrl) & kMpuCtrlEnable) == 0) {
    return 0;
  }
  reg(kMpuRnr) = regions - 1u;
  const std::uint32_t base = reg(kMpuRbar) & ~0x1Fu;
  const std::uint32_t attributes = reg(kMpuRasr);
  const bool guards = base == address_of(&__stack_guard_start) && (attributes & kRasrEnable) != 0 &&
                      (attributes & kRasrAccessMask) == static_cast<std::uint32_t>(Access::none);
  return guards ? 1u << (((attributes >> 1) & 0x1Fu) + 1u) : 0u;
}

}  // namespace wiper::board::cortex_m::mpu

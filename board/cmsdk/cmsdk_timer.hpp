#pragma once

#include <cstdint>

namespace wiper::board {

/// The CMSDK APB timer (Arm DDI0479C, §4.5) as a free-running cycle counter: a 32-bit
/// down-counter clocked by the peripheral clock (the core clock on the MPS2), reloaded with
/// 0xFFFFFFFF, so the cycles since start are 0xFFFFFFFF − VALUE modulo 2^32. Unlike SysTick it
/// wraps only every 2^32 cycles, which makes it the exact clock between two ticks.
class CmsdkTimer {
 public:
  explicit constexpr CmsdkTimer(std::uintptr_t base) : base_(base) {}

  void start() const {
    reg(kControl) = 0u;
    reg(kReload) = 0xFFFFFFFFu;
    reg(kValue) = 0xFFFFFFFFu;
    reg(kControl) = kEnable;
  }

  /// Cycles since start(), modulo 2^32.
  std::uint32_t cycles() const { return 0xFFFFFFFFu - reg(kValue); }

 private:
  static constexpr std::uintptr_t kControl = 0x000;
  static constexpr std::uintptr_t kValue = 0x004;
  static constexpr std::uintptr_t kReload = 0x008;
  static constexpr std::uint32_t kEnable = 1u << 0;

  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
};

}  // namespace wiper::board

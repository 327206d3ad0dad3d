#pragma once

#include <cstdint>

namespace wiper::board {

/// The CMSDK APB watchdog (Arm DDI0479C, §4.6): a down-counter clocked by the core clock. At
/// zero it raises its interrupt (NMI on the MPS2) and reloads; at zero again with the interrupt
/// still pending it resets the system. A kick clears the interrupt, which reloads the count.
class CmsdkWatchdog {
 public:
  explicit constexpr CmsdkWatchdog(std::uintptr_t base) : base_(base) {}

  /// Starts the watchdog with `load_cycles` on the first call, restarts its count after.
  void kick(std::uint32_t load_cycles) {
    if (started_) {
      reload();
      return;
    }
    reg(kLock) = kUnlockKey;
    reg(kLoad) = load_cycles;
    reg(kControl) = kInterruptEnable | kResetEnable;
    reg(kLock) = 0u;
    started_ = true;
  }

  /// Restarts the count if kick() has started the watchdog; nothing otherwise.
  void reload_if_started() {
    if (started_) {
      reload();
    }
  }

 private:
  void reload() {
    reg(kLock) = kUnlockKey;
    reg(kInterruptClear) = 1u;
    reg(kLock) = 0u;
  }

  static constexpr std::uintptr_t kLoad = 0x000;
  static constexpr std::uintptr_t kControl = 0x008;
  static constexpr std::uintptr_t kInterruptClear = 0x00C;
  static constexpr std::uintptr_t kLock = 0xC00;
  static constexpr std::uint32_t kInterruptEnable = 1u << 0;
  static constexpr std::uint32_t kResetEnable = 1u << 1;
  static constexpr std::uint32_t kUnlockKey = 0x1ACCE551u;

  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
  bool started_ = false;
};

}  // namespace wiper::board

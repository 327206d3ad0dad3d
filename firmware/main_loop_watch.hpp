#pragma once

#include <atomic>
#include <cstdint>

namespace wiper::firmware {

/// The watchdog's second condition (issue 21): the tick feeds the board's watchdog only while
/// the main loop is alive too, so a main loop stuck in a command, a learn or a plan resets the
/// board as a stopped tick does. The main loop, and the long jobs it runs (the plan's search,
/// through its progress callback), call beat(); the tick calls feed_due() once a tick and kicks
/// the watchdog only when it is true: a beat came within the last `stall_ticks` ticks.
/// beat() may run in the main loop while the tick interrupt runs feed_due().
class MainLoopWatch {
 public:
  explicit constexpr MainLoopWatch(std::uint32_t stall_ticks) : stall_ticks_(stall_ticks) {}

  void beat() { beats_.fetch_add(1, std::memory_order_relaxed); }

  /// Call once a tick (one caller only).
  bool feed_due() {
    const std::uint32_t beats = beats_.load(std::memory_order_relaxed);
    if (beats != seen_) {
      seen_ = beats;
      quiet_ticks_ = 0;
      return true;
    }
    if (quiet_ticks_ < stall_ticks_) {
      ++quiet_ticks_;
      return true;
    }
    return false;
  }

 private:
  std::uint32_t stall_ticks_;
  std::atomic<std::uint32_t> beats_{0};
  std::uint32_t seen_ = 0;         // the tick's side
  std::uint32_t quiet_ticks_ = 0;  // ticks since seen_ changed
};

}  // namespace wiper::firmware

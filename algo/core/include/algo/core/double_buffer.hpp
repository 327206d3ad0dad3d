#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace wiper {

/// A value handed from one context to another on one core without a lock (the control tick and
/// the background, which preempt each other but never run at once). One writer fills the slot
/// readers are not pointed at and publishes it by one atomic store of a sequence number; a
/// reader copies the published slot and keeps the copy only if at most one publish came during
/// it (a second one would have refilled the slot it was copying), else it copies again.
///
/// Either side may be the higher-priority one: a tick that reads cannot be preempted by the
/// background's write, and a background read preempted by the tick's publishes retries. A
/// reader preempted by two publishes in a row retries at most once per pair of publishes, so a
/// writer publishing at the tick's rate cannot starve a reader that copies within a tick.
template <typename T>
class DoubleBuffer {
 public:
  /// Writer side: publishes `value` as the newest.
  void publish(const T& value) {
    const std::uint32_t next = sequence_.load(std::memory_order_relaxed) + 1u;
    slots_[next & 1u] = value;
    sequence_.store(next, std::memory_order_release);
  }

  /// Reader side: the newest value into `out` if one was published after the one `seen` names
  /// (0: none yet), and `seen` names it then. False (`out` untouched) when nothing is newer.
  bool take(T& out, std::uint32_t& seen) const {
    for (;;) {
      const std::uint32_t sequence = sequence_.load(std::memory_order_acquire);
      if (sequence == seen) {
        return false;
      }
      out = slots_[sequence & 1u];
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) - sequence <= 1u) {
        seen = sequence;
        return true;
      }
    }
  }

  /// How many values have been published (0: none).
  std::uint32_t published() const { return sequence_.load(std::memory_order_acquire); }

 private:
  std::array<T, 2> slots_{};
  std::atomic<std::uint32_t> sequence_{0};
};

}  // namespace wiper

#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

namespace wiper::board::stm32h743 {

/// A single-producer, single-consumer byte queue between thread code and an interrupt handler,
/// over caller-owned storage whose size is a power of two. Each index is written by one side
/// only; acquire/release orders the bytes before the index that publishes them. Neither side
/// ever waits.
class ByteRing {
 public:
  constexpr explicit ByteRing(std::span<std::byte> storage) : storage_(storage) {}

  bool valid() const { return !storage_.empty() && (storage_.size() & (storage_.size() - 1)) == 0; }
  bool empty() const {
    return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire);
  }

  // Producer side.
  std::size_t push(std::span<const std::byte> bytes) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t used = head - tail_.load(std::memory_order_acquire);
    const std::size_t room = storage_.size() - used;
    const std::size_t count = bytes.size() < room ? bytes.size() : room;
    for (std::size_t k = 0; k < count; ++k) {
      storage_[(head + k) & mask()] = bytes[k];
    }
    head_.store(head + static_cast<std::uint32_t>(count), std::memory_order_release);
    return count;
  }
  bool push(std::byte byte) { return push(std::span(&byte, 1)) == 1; }

  // Consumer side.
  std::size_t pop(std::span<std::byte> out) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t used = head_.load(std::memory_order_acquire) - tail;
    const std::size_t count = out.size() < used ? out.size() : used;
    for (std::size_t k = 0; k < count; ++k) {
      out[k] = storage_[(tail + k) & mask()];
    }
    tail_.store(tail + static_cast<std::uint32_t>(count), std::memory_order_release);
    return count;
  }
  bool pop(std::byte& byte) { return pop(std::span(&byte, 1)) == 1; }

 private:
  std::uint32_t mask() const { return static_cast<std::uint32_t>(storage_.size() - 1); }

  std::span<std::byte> storage_;
  // Free-running counts of bytes pushed and popped: they differ by at most the capacity.
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
};

}  // namespace wiper::board::stm32h743

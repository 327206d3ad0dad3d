#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace wiper::board {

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
    copy_in(head & mask(), bytes.first(count));
    head_.store(head + static_cast<std::uint32_t>(count), std::memory_order_release);
    return count;
  }
  bool push(std::byte byte) { return push(std::span(&byte, 1)) == 1; }

  // Consumer side.
  std::size_t pop(std::span<std::byte> out) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t used = head_.load(std::memory_order_acquire) - tail;
    const std::size_t count = out.size() < used ? out.size() : used;
    copy_out(tail & mask(), out.first(count));
    tail_.store(tail + static_cast<std::uint32_t>(count), std::memory_order_release);
    return count;
  }
  bool pop(std::byte& byte) { return pop(std::span(&byte, 1)) == 1; }

 private:
  // In at most two copies, around the storage's end: a line or a frame costs about what a
  // memcpy of it does, not a loop step per byte.
  void copy_in(std::size_t at, std::span<const std::byte> bytes) {
    const std::size_t first =
        bytes.size() < storage_.size() - at ? bytes.size() : storage_.size() - at;
    std::memcpy(storage_.data() + at, bytes.data(), first);
    std::memcpy(storage_.data(), bytes.data() + first, bytes.size() - first);
  }
  void copy_out(std::size_t at, std::span<std::byte> out) const {
    const std::size_t first = out.size() < storage_.size() - at ? out.size() : storage_.size() - at;
    std::memcpy(out.data(), storage_.data() + at, first);
    std::memcpy(out.data() + first, storage_.data(), out.size() - first);
  }

  std::uint32_t mask() const { return static_cast<std::uint32_t>(storage_.size() - 1); }

  std::span<std::byte> storage_;
  // Free-running counts of bytes pushed and popped: they differ by at most the capacity.
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
};

}  // namespace wiper::board

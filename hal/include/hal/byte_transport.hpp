#pragma once

#include <cstddef>
#include <span>

namespace wiper::hal {

/// A byte pipe (a UART, a pty, an in-memory pair). Never blocks: each call moves what it can
/// now and says how much. Framing and integrity checks belong to the protocol above it.
class ByteTransport {
 public:
  /// Queues up to bytes.size() bytes; returns how many were taken (0 when the sender is full).
  std::size_t write(std::span<const std::byte> bytes) { return do_write(bytes); }
  /// Takes up to buffer.size() received bytes; returns how many were stored (0 when none).
  std::size_t read(std::span<std::byte> buffer) { return do_read(buffer); }

 protected:
  ByteTransport() = default;
  ~ByteTransport() = default;
  ByteTransport(const ByteTransport&) = delete;
  ByteTransport& operator=(const ByteTransport&) = delete;

 private:
  virtual std::size_t do_write(std::span<const std::byte> bytes) = 0;
  virtual std::size_t do_read(std::span<std::byte> buffer) = 0;
};

}  // namespace wiper::hal

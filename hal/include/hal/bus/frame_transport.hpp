#pragma once

#include <cstddef>
#include <span>

namespace wiper::hal::bus {

/// Moves whole frames (datagrams): a CAN FD or UDP link, or a byte stream with framing
/// (CobsFrameTransport). Never blocks.
class FrameTransport {
 public:
  /// Sends one frame; false if it cannot be taken now (it is then lost, as on a real bus).
  bool send(std::span<const std::byte> frame) { return do_send(frame); }
  /// Takes the next received frame into `buffer`; returns its size, 0 when none is waiting.
  /// A frame longer than the buffer is dropped (and counted by the implementation).
  std::size_t receive(std::span<std::byte> buffer) { return do_receive(buffer); }

 protected:
  FrameTransport() = default;
  ~FrameTransport() = default;
  FrameTransport(const FrameTransport&) = delete;
  FrameTransport& operator=(const FrameTransport&) = delete;

 private:
  virtual bool do_send(std::span<const std::byte> frame) = 0;
  virtual std::size_t do_receive(std::span<std::byte> buffer) = 0;
};

}  // namespace wiper::hal::bus

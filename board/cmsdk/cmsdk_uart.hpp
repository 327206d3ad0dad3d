#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/byte_transport.hpp"

namespace wiper::board {

/// Arm CMSDK APB UART (Cortex-M System Design Kit TRM, DDI 0479, 4.3): one byte of TX and RX
/// buffering, polled. write() and read() never block: they move what the UART can take now.
class CmsdkUart final : public hal::ByteTransport {
 public:
  explicit constexpr CmsdkUart(std::uintptr_t base) : base_(base) {}

  /// Enables TX and RX at pclk_hz / baud_divisor baud. The TRM requires a divisor of at
  /// least 16; false (and the UART untouched) otherwise.
  bool start(std::uint32_t baud_divisor);

  /// Bytes a sender overran (RX overrun) since start; the UART has no room to keep them.
  std::uint32_t rx_overruns() const { return rx_overruns_; }

  /// From now on received bytes are taken by on_receive_interrupt() (the board wires the
  /// UART's RX interrupt to it) into a ring that read() empties: the one-byte data register
  /// no longer limits a read to what arrived since the last one.
  void use_receive_interrupt();
  /// The RX interrupt: moves every received byte into the ring (dropping, and counting as
  /// overruns, what does not fit).
  void on_receive_interrupt();
  /// Times on_receive_interrupt() ran: the bus's interrupt load (at least a byte each).
  std::uint32_t receive_interrupts() const { return receive_interrupts_; }

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override;
  std::size_t do_read(std::span<std::byte> buffer) override;

  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
  std::uint32_t rx_overruns_ = 0;
  // Single producer (the interrupt) and single consumer (read()): each index is written by
  // one side only, and a 32-bit store is atomic on ARMv7-M.
  static constexpr std::uint32_t kRingBytes = 512;  ///< three state frames
  std::array<std::byte, kRingBytes> ring_{};
  volatile std::uint32_t ring_head_ = 0;  ///< next write (interrupt)
  volatile std::uint32_t ring_tail_ = 0;  ///< next read (read())
  bool interrupt_driven_ = false;
  volatile std::uint32_t receive_interrupts_ = 0;
};

}  // namespace wiper::board

#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "byte_ring.hpp"
#include "hal/byte_transport.hpp"
#include "hal/console.hpp"

namespace wiper::board::stm32h743 {

/// An STM32H7 USART, 8N1, with its hardware FIFOs on: interrupt-driven reception into a ring
/// and transmission from a ring, an interrupt per FIFO threshold (and the receiver timeout for
/// a frame's tail), not per byte. write() and read() never block; they move what the rings hold
/// or have room for. The pins and the peripheral clock are the board's to set up first.
class Usart final : public hal::ByteTransport {
 public:
  constexpr Usart(std::uintptr_t base, std::uint32_t irq, std::span<std::byte> rx_storage,
                  std::span<std::byte> tx_storage)
      : base_(base), irq_(irq), rx_(rx_storage), tx_(tx_storage) {}

  /// Starts the USART at `baud` from a kernel clock of `kernel_hz`, oversampling by 16 where the
  /// divider allows it, else by 8, and enables its interrupt at NVIC `priority`. False (and the
  /// USART untouched) if no divider of at least 16 comes within 1 % of `baud`, or a ring's
  /// size is not a power of two.
  bool start(std::uint32_t kernel_hz, std::uint32_t baud, std::uint8_t priority);

  /// The interrupt handler's body: drains the receive FIFO into the ring, refills the transmit
  /// FIFO from the ring, counts and clears receive errors and the receiver timeout.
  void service();

  /// Queues all of `bytes`, moving bytes to the wire itself while the ring is full, so it also
  /// makes progress where the interrupt cannot run (a fault handler). For the console only.
  void write_all(std::span<const std::byte> bytes);

  /// Returns once every queued byte has left the wire (same polling as write_all).
  void drain();

  /// `feed` runs in write_all's and drain's waits from now on (a fatal report's watchdog feed).
  void keep_alive_with(void (*feed)()) { feed_ = feed; }

  /// Bytes lost because the receive ring was full, or the FIFO overran before the handler ran.
  std::uint32_t rx_lost() const { return rx_lost_; }
  /// Bytes received with a framing, noise or parity error (kept: the protocol's CRC decides).
  std::uint32_t rx_errors() const { return rx_errors_; }
  /// Times service() ran (its interrupts, and any caller's): the bus's interrupt load.
  std::uint32_t interrupts() const { return interrupts_; }

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override;
  std::size_t do_read(std::span<std::byte> buffer) override;

  void enable_tx_interrupt();
  void transmit_one();
  void keep_alive() const;

  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
  std::uint32_t irq_;
  ByteRing rx_;  // producer: service(); consumer: read()
  ByteRing tx_;  // producer: write(); consumer: service(), or the poller with interrupts masked
  bool started_ = false;
  void (*feed_)() = nullptr;
  volatile std::uint32_t rx_lost_ = 0;
  volatile std::uint32_t rx_errors_ = 0;
  volatile std::uint32_t interrupts_ = 0;
};

/// Console text on a USART (blocking while its ring is full; "\n" goes out as "\r\n").
class UsartConsole final : public hal::Console {
 public:
  explicit constexpr UsartConsole(Usart& usart) : usart_(usart) {}

 private:
  void do_write(const char* text, std::size_t length) override;
  void do_flush() override { usart_.drain(); }

  Usart& usart_;
};

}  // namespace wiper::board::stm32h743

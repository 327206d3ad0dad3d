#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "byte_ring.hpp"
#include "hal/byte_transport.hpp"
#include "hal/sim_link_records.hpp"

namespace wiper::board {

/// The emulator's link to a simulated arm (QEMU only, docs/firmware.md "The simulation link"):
/// two host FIFOs by semihosting, carrying records (hal/sim_link_records.hpp) of two channels,
/// the joint-torque bus and the command port. Each bus write is one record to the arm, which
/// answers every one with one bus record, preceded by what the bench typed since (a few bytes
/// a tick, as a UART brings them). The tick's read of that answer blocks in the semihosting
/// call: host time that QEMU's virtual clock (-icount) does not see, so the arm steps once per
/// tick on the board's time and the bench's input arrives at a tick the run determines, not at
/// a wall-clock moment. The command port's output goes to the arm in order with the bus.
/// Simulation only: a real bus never blocks.
class SimulationLink {
 public:
  /// Opens `to_arm` for writing, then `from_arm` for reading (the arm opens them in the same
  /// order); false if either cannot be opened.
  bool open(const char* to_arm, const char* from_arm);

  /// The bus: write() sends a command, read() gives the answer's bytes (waiting for it).
  hal::ByteTransport& bus() { return bus_; }
  /// The command port: read() gives the bench's bytes received so far (never waits), write()
  /// sends the replies.
  hal::ByteTransport& commands() { return commands_; }
  /// The bench's bytes dropped because the command port's buffer was full.
  std::uint32_t commands_dropped() const { return commands_dropped_; }

 private:
  class Bus final : public hal::ByteTransport {
   public:
    explicit Bus(SimulationLink& link) : link_(link) {}

   private:
    std::size_t do_write(std::span<const std::byte> bytes) override;
    std::size_t do_read(std::span<std::byte> buffer) override;
    SimulationLink& link_;
  };
  class Commands final : public hal::ByteTransport {
   public:
    explicit Commands(SimulationLink& link) : link_(link) {}

   private:
    std::size_t do_write(std::span<const std::byte> bytes) override;
    std::size_t do_read(std::span<std::byte> buffer) override { return link_.typed_.pop(buffer); }
    SimulationLink& link_;
  };

  // One record in one semihosting write (a call the interrupts cannot split); false if the
  // host took none.
  bool send(hal::SimChannel channel, std::span<const std::byte> payload);
  // Records of at most kMaxPayloadBytes; what was sent (less only if the host took none).
  std::size_t send_chunks(hal::SimChannel channel, std::span<const std::byte> bytes);
  // Reads until the next bus record has come; the bench's bytes before it go to typed_.
  void receive_answer();

  static constexpr std::size_t kMaxPayloadBytes = 256;

  Bus bus_{*this};
  Commands commands_{*this};
  static constexpr std::size_t kReadBytes = 512;  // an answer is 170 bytes, the typed 15

  hal::SimRecordReader<kReadBytes> records_;
  std::array<std::byte, kReadBytes> answer_{};  // the last bus record's payload
  std::size_t answer_size_ = 0;
  std::size_t answer_next_ = 0;
  std::uint32_t unanswered_ = 0;  // bus records sent whose answer has not been read
  std::array<std::byte, 256> typed_storage_{};
  ByteRing typed_{typed_storage_};  // producer: the tick (receive_answer); consumer: commands()
  std::uint32_t commands_dropped_ = 0;
  int to_arm_ = -1;
  int from_arm_ = -1;
};

}  // namespace wiper::board

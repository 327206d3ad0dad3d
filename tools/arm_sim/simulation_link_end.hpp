#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "hal/byte_transport.hpp"
#include "hal/sim_link_records.hpp"

namespace wiper::tools {

/// The arm's end of the emulator's simulation link (the board's end is board::SimulationLink;
/// records of hal/sim_link_records.hpp on two FIFOs). One cycle per bus record from the board:
/// next_cycle() waits for it (the command port's output before it is handed over), bus() reads
/// the command's bytes and takes the answer's, answer() sends the answer, with what the bench
/// typed (at most kTypedBytesPerCycle of it), in one write. Every bus record gets one answer,
/// empty if nothing was written: the board's read of it then returns.
class SimulationLinkEnd {
 public:
  /// The command port's bytes per cycle: a 115 200-baud UART brings about 11.5 a millisecond.
  static constexpr std::size_t kTypedBytesPerCycle = 12;

  /// Opens `to_arm` for reading (at once), then `from_arm` for writing (waits for the board to
  /// open it), the order the board opens them in.
  SimulationLinkEnd(const std::string& to_arm, const std::string& from_arm);
  ~SimulationLinkEnd();
  SimulationLinkEnd(const SimulationLinkEnd&) = delete;
  SimulationLinkEnd& operator=(const SimulationLinkEnd&) = delete;

  bool ok() const { return in_ >= 0 && out_ >= 0; }

  enum class Wait { cycle, idle, closed };
  /// Waits up to `timeout` for the board's next bus record (cycle), or gives up (idle), or the
  /// board has closed the link (closed: QEMU ended). The command port's output that came before
  /// it is appended to `console`.
  Wait next_cycle(std::string& console, std::chrono::milliseconds timeout);

  /// The bus's bytes: read gives this cycle's command, write adds to its answer.
  hal::ByteTransport& bus() { return bus_; }
  /// Queues the bench's bytes for the board's command port.
  void type(std::string_view text) { typed_.append(text); }
  /// Sends this cycle's answer (after the bench's bytes due this cycle).
  void answer();

 private:
  class Bus final : public hal::ByteTransport {
   public:
    explicit Bus(SimulationLinkEnd& end) : end_(end) {}

   private:
    std::size_t do_write(std::span<const std::byte> bytes) override;
    std::size_t do_read(std::span<std::byte> buffer) override;
    SimulationLinkEnd& end_;
  };

  // What has come so far, whole records first; false at EOF.
  bool read_available();

  Bus bus_{*this};
  hal::SimRecordReader<8192> records_;
  std::vector<std::byte> command_;  // this cycle's bus bytes
  std::size_t command_next_ = 0;
  std::vector<std::byte> answer_;
  std::string typed_;
  bool cycle_open_ = false;  // a bus record is waiting for its answer
  int in_ = -1;
  int out_ = -1;
};

}  // namespace wiper::tools

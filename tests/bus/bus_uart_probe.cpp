// The joint-torque bus over the board's real UART (the CMSDK UART of the QEMU boards), against
// the host's simulated joints on the other end of a pseudo-terminal (tests/bus/bus_uart_test.py
// starts both). The board sends a command each cycle and waits — lock-step — for the answer;
// frames lost before the host side is connected are sent again. Passes when the link reached
// ACTIVE, once answering no cycle went unanswered, and the bus's interrupts a cycle (issue 21)
// stayed within one per byte of the cycle's state frame: the CMSDK UART holds one byte, so that
// is its floor and its bound, and a receive interrupt left pending would exceed it at once.
#include <cstdint>

#include "board/board.hpp"
#include "hal/bus/cobs.hpp"
#include "hal/bus/cobs_frame_transport.hpp"
#include "hal/bus/frame.hpp"
#include "hal/bus/joint_bus.hpp"
#include "hal/bus/link_state_machine.hpp"
#include "hal/console_stream.hpp"

int main() {
  using namespace wiper::hal::bus;
  wiper::board::init();
  wiper::hal::ConsoleStream out(wiper::board::console());
  CobsFrameTransport frames(wiper::board::serial(), 1000000);
  FramedJointBus bus(frames, FramedJointBus::Streams{},
                     JointLimits::uniform(2147483647, 2147483647, 200000));
  LinkStateMachine link;
  LinkOutputs outputs;
  constexpr std::uint32_t kCycles = 300;
  constexpr std::uint32_t kAttempts = 20000;
  constexpr std::uint32_t kInterruptsPerCycleLimit =
      wiper::hal::cobs_max_encoded_size(kStateFrameBytes) + 1;  // the encoded frame, its delimiter
  std::uint32_t answered = 0;
  std::uint32_t missed_after_first = 0;
  std::uint32_t interrupts_at_first = 0;
  for (std::uint32_t attempt = 0; attempt < kAttempts && answered < kCycles; ++attempt) {
    JointCommand command;
    command.mode = outputs.mode;
    command.enable_request = answered > 150;
    command.torque_nm.fill(outputs.mode == CommandMode::torque ? 0.5f : 0.0f);
    (void)bus.send(command, attempt * 1000u);
    JointState state;
    bool got = false;
    for (std::uint32_t spin = 0; spin < 2000000 && !got; ++spin) {  // ~0.3 s: host latency
      got = bus.receive(state) == Reception::accepted;
    }
    missed_after_first += !got && answered > 0 ? 1 : 0;
    if (got && answered == 0) {
      interrupts_at_first = wiper::board::bus_interrupts();
    }
    answered += got ? 1 : 0;
    LinkInputs in;
    in.answered = got;
    in.enable_request = command.enable_request;
    in.setpoint_synced = true;
    outputs = link.step(in);
  }
  // Over the cycles after the first answer (before it the host side was not yet connected).
  const std::uint32_t interrupts = wiper::board::bus_interrupts() - interrupts_at_first;
  const std::uint32_t cycles = answered > 1 ? answered - 1 : 1;
  const std::uint32_t per_cycle = (interrupts + cycles - 1) / cycles;
  const ReceiveCounters& c = bus.counters();
  out << "bus over UART on " << wiper::board::info().name << ": answered " << answered
      << ", missed after the first " << missed_after_first << ", link " << to_string(link.state())
      << ", crc " << c.crc << ", length " << c.length << ", old " << c.duplicate_or_old
      << ", stuffing " << frames.counters().bad_stuffing << '\n';
  out << "bus interrupts: " << per_cycle << " a cycle (limit " << kInterruptsPerCycleLimit << ", "
      << interrupts << " over " << cycles << " cycles)\n";
  wiper::board::console().flush();
  const bool linked =
      link.state() == LinkState::active && answered == kCycles && missed_after_first == 0;
  return linked && per_cycle <= kInterruptsPerCycleLimit ? 0 : 1;
}

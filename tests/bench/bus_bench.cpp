// The joint-torque bus per 1 kHz cycle (docs/PERFORMANCE.md): the master encodes a command,
// the arm's receiver decodes and checks it, the arm encodes a state, the master's receiver
// decodes and checks it, the link state machine steps; plus the frames' sizes on the wire.
// Prints, asserts nothing.
//
//   host:  bus_bench       QEMU: scripts/bench (-icount shift=0: one ns is one instruction)

#include <array>

#include "bench.hpp"
#include "hal/bus/board_link.hpp"
#include "hal/bus/cobs.hpp"
#include "hal/bus/cobs_frame_transport.hpp"
#include "hal/bus/link_state_machine.hpp"
#include "hal/bus/receiver.hpp"
#include "hal/mock/byte_pipe.hpp"
#include "hal/mock/joint_plant.hpp"
#include "hal/mock/simulated_joints.hpp"

namespace {

using namespace wiper::hal::bus;

wiper::hal::Decimal hal_decimal(double v) {
  return wiper::hal::Decimal{v, 4};
}

JointLimits limits() {
  return JointLimits::uniform(3000000, 2000000, 200000);
}

}  // namespace

int main() {
  wiper::board::init();
  wiper::hal::ConsoleStream out(wiper::board::console());
  FrameReceiver<CommandFrame> arm;
  FrameReceiver<StateFrame> master;
  arm.configure(0x0101, 0x1234, limits());
  master.configure(0x0102, 0x1234, limits());
  LinkStateMachine link;
  std::array<std::byte, kMaxFrameBytes> wire{};
  CommandFrame command;
  command.header = {MessageType::command, 0x0101, 0x1234, 0, 0, 0};
  command.mode = CommandMode::torque;
  StateFrame state;
  state.header = {MessageType::state, 0x0102, 0x1234, 0, 0, 0};
  state.joint_valid_mask = 0x7F;
  std::uint32_t cycle = 0;
  LinkInputs in;
  in.enable_request = true;
  out << "bus cycle, on " << wiper::board::info().name << '\n';
  // The board's share: encode the command, decode and check the state, step the link.
  std::uint32_t board_cycle = 0;
  StateFrame incoming = state;
  std::array<std::byte, kMaxFrameBytes> state_wire{};
  const double with_arm =
      wiper::bench::measure(out, "  board (encode command, receive state, link step)", 10'000, [&] {
        ++board_cycle;
        command.header.sequence = board_cycle;
        command.torque_mnm[0] = static_cast<std::int32_t>(board_cycle % 1000u);
        wiper::bench::keep(encode(command, wire));
        incoming.header.sequence = board_cycle;
        incoming.header.time_us = board_cycle * 1000u;
        incoming.sample_counter = board_cycle;
        const std::size_t n = encode(incoming, state_wire);  // the arm's work: not timed apart
        StateFrame received;
        in.answered = master.receive(std::span<const std::byte>(state_wire.data(), n), received) ==
                      Reception::accepted;
        wiper::bench::keep(link.step(in));
      });
  master.configure(0x0102, 0x1234, limits());
  wiper::bench::measure(out, "  encoding a command alone", 10'000, [&] {
    ++command.header.sequence;
    wiper::bench::keep(encode(command, wire));
  });
  wiper::bench::measure(out, "  decoding a state alone (frame checks, no link rules)", 10'000, [&] {
    StateFrame decoded;
    wiper::bench::keep(
        decode(std::span<const std::byte>(state_wire.data(), kStateFrameBytes), decoded));
  });
  wiper::bench::measure(out, "  one link step alone", 10'000,
                        [&] { wiper::bench::keep(link.step(in)); });
  int nothing = 0;
  wiper::bench::measure(out, "  an empty measurement (the loop's own cost)", 10'000,
                        [&] { wiper::bench::keep(++nothing); });
  const double arm_share =
      wiper::bench::measure(out, "  encoding the arm's state alone (to subtract)", 10'000, [&] {
        ++board_cycle;
        incoming.header.sequence = board_cycle;
        wiper::bench::keep(encode(incoming, state_wire));
      });
  out << "  bus cycle, the board's share: " << hal_decimal(with_arm - arm_share) << "\n";
  wiper::bench::measure(
      out, "  both ends (command and state each encoded and received)", 10'000, [&] {
        ++cycle;
        command.header.sequence = cycle;
        command.header.time_us = cycle * 1000u;
        for (std::size_t j = 0; j < kJoints; ++j) {
          command.torque_mnm[j] = static_cast<std::int32_t>((cycle * 7u + j) % 1000u);
        }
        CommandFrame received_command;
        std::size_t n = encode(command, wire);
        (void)arm.receive(std::span<const std::byte>(wire.data(), n), received_command);
        state.header.sequence = cycle;
        state.header.time_us = cycle * 1000u;
        state.header.ack_sequence = arm.last_sequence();
        state.sample_counter = cycle;
        state.position_urad[0] = static_cast<std::int32_t>(cycle % 1000u);
        StateFrame received_state;
        n = encode(state, wire);
        in.answered = master.receive(std::span<const std::byte>(wire.data(), n), received_state) ==
                      Reception::accepted;
        wiper::bench::keep(link.step(in));
      });
  // The board's whole bus cycle as the firmware runs it: BoardLink over COBS over a byte
  // stream (the UART's ring), against the simulated joints; only the board's calls are timed.
  {
    static wiper::hal::mock::BytePipe<1024> pipe;
    static CobsFrameTransport board_frames(pipe.first());
    static CobsFrameTransport arm_frames(pipe.second());
    static wiper::hal::mock::IndependentJoints plant;
    static wiper::hal::mock::SimulatedJoints joints(arm_frames, plant, {});
    static BoardLink board(board_frames);
    std::array<float, kJoints> torque{};
    std::uint64_t received = 0;
    std::uint64_t sent = 0;
    std::uint64_t worst = 0;
    constexpr std::uint32_t kCycles = 2000;
    std::uint32_t active = 0;
    for (std::uint32_t k = 0; k < kCycles; ++k) {
      const std::uint64_t start = wiper::board::now_ns();
      board.begin_cycle(
          {.enable = true, .fault_reset = false, .hold = false, .setpoint_synced = true});
      const std::uint64_t begun = wiper::board::now_ns();
      torque[0] = board.active() ? 0.1f * static_cast<float>(k % 10u) : 0.0f;
      (void)board.send(torque, false);
      const std::uint64_t end = wiper::board::now_ns();
      received += begun - start;
      sent += end - begun;
      worst = end - start > worst ? end - start : worst;
      active += board.active() ? 1u : 0u;
      joints.step();  // the arm's side, not timed
    }
    out << "  board link cycle over COBS (receive, link, send): mean "
        << static_cast<std::uint32_t>((received + sent) / kCycles) << " ns (receive and link "
        << static_cast<std::uint32_t>(received / kCycles) << ", send "
        << static_cast<std::uint32_t>(sent / kCycles) << "), worst "
        << static_cast<std::uint32_t>(worst) << " ns (" << kCycles << " cycles, " << active
        << " active)\n";
  }
  out << "  accepted: commands " << arm.counters().accepted << ", states "
      << master.counters().accepted << " (jumps " << master.counters().position_jump << ", stale "
      << master.counters().stale << ", old " << master.counters().duplicate_or_old << "), link "
      << to_string(link.state()) << '\n';
  out << "  frames: command " << static_cast<unsigned>(kCommandFrameBytes) << " B, state "
      << static_cast<unsigned>(kStateFrameBytes) << " B; on a UART with COBS and a 0x00 "
      << "delimiter "
      << static_cast<unsigned>(wiper::hal::cobs_max_encoded_size(kCommandFrameBytes) + 1) << " + "
      << static_cast<unsigned>(wiper::hal::cobs_max_encoded_size(kStateFrameBytes) + 1)
      << " B per cycle\n";
  wiper::board::console().flush();
  return 0;
}

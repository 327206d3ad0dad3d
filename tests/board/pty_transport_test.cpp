// The host's POSIX transport: frames through a real pseudo-terminal pair, COBS-framed, as the
// bus will run against a firmware image's UART in QEMU.
#include "pty_transport.hpp"

#include <array>

#include "hal/bus/cobs_frame_transport.hpp"
#include "unit_test.hpp"

TEST_GROUP(PtyTransport){};

TEST(PtyTransport, FramesCrossAPseudoTerminalPair) {
  wiper::board::PtyTransport controller;
  CHECK(controller.ok());
  wiper::board::PtyTransport peer(controller.slave_path());
  CHECK(peer.ok());
  wiper::hal::bus::CobsFrameTransport board_side(controller);
  wiper::hal::bus::CobsFrameTransport arm_side(peer);
  std::array<std::byte, wiper::hal::bus::kMaxFrameBytes> bytes{};
  for (std::uint32_t k = 1; k <= 20; ++k) {
    wiper::hal::bus::CommandFrame command;
    command.header.sequence = k;
    command.torque_mnm[0] = static_cast<std::int32_t>(k * 1000);
    const std::size_t n = wiper::hal::bus::encode(command, bytes);
    CHECK(board_side.send(std::span<const std::byte>(bytes.data(), n)));
    std::size_t got = 0;
    for (int spin = 0; spin < 100000 && got == 0; ++spin) {  // the kernel moves the bytes
      got = arm_side.receive(bytes);
    }
    UNSIGNED_LONGS_EQUAL(wiper::hal::bus::kCommandFrameBytes, got);
    wiper::hal::bus::CommandFrame back;
    CHECK(wiper::hal::bus::decode(std::span<const std::byte>(bytes.data(), got), back) ==
          wiper::hal::bus::FrameError::none);
    UNSIGNED_LONGS_EQUAL(k, back.header.sequence);
    LONGS_EQUAL(static_cast<long>(k * 1000), back.torque_mnm[0]);
  }
  const wiper::board::PtyTransport missing("/nonexistent/tty");
  CHECK(!missing.ok());
}

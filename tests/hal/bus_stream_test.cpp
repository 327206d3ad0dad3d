// Frames over a byte stream (COBS + 0x00): through an in-memory null-modem pair, with damage
// on the wire, and the whole closed loop over it.
#include <array>
#include <cstring>
#include <initializer_list>

#include "hal/bus/cobs_frame_transport.hpp"
#include "hal/bus/joint_bus.hpp"
#include "hal/mock/byte_pipe.hpp"
#include "hal/mock/simulated_joints.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using namespace wiper::hal::bus;

std::array<std::byte, kMaxFrameBytes> g_frame;
std::array<std::byte, kMaxFrameBytes> g_received;

}  // namespace

TEST_GROUP(BusStream){};

TEST(BusStream, FramesCrossTheStreamWholeAndInOrder) {
  static wiper::hal::mock::BytePipe<2048> pipe;
  static CobsFrameTransport sender(pipe.first());
  static CobsFrameTransport receiver(pipe.second());
  for (std::uint32_t k = 1; k <= 6; ++k) {
    StateFrame state;
    state.header.sequence = k;
    state.sample_counter = k * 3;  // zero bytes inside: stuffed away
    state.joint_valid_mask = 0x7F;
    const std::size_t n = encode(state, g_frame);
    CHECK(sender.send(std::span<const std::byte>(g_frame.data(), n)));
  }
  for (std::uint32_t k = 1; k <= 6; ++k) {
    const std::size_t n = receiver.receive(g_received);
    UNSIGNED_LONGS_EQUAL(kStateFrameBytes, n);
    StateFrame back;
    CHECK(decode(std::span<const std::byte>(g_received.data(), n), back) == FrameError::none);
    UNSIGNED_LONGS_EQUAL(k, back.header.sequence);
  }
  UNSIGNED_LONGS_EQUAL(0, receiver.receive(g_received));
}

TEST(BusStream, DamageOnTheWireCostsOnlyTheFramesItHits) {
  static wiper::hal::mock::BytePipe<4096> pipe;
  static CobsFrameTransport receiver(pipe.second());
  wiper::test::Xorshift32 random{3u};
  std::array<std::byte, CobsFrameTransport::kEncodedBytes> wire{};
  int damaged = 0;
  int whole = 0;
  for (std::uint32_t k = 1; k <= 200; ++k) {
    CommandFrame command;
    command.header.sequence = k;
    const std::size_t n = encode(command, g_frame);
    std::size_t m = wiper::hal::cobs_encode(std::span<const std::byte>(g_frame.data(), n), wire);
    const std::uint32_t fate = random.below(10);
    if (fate == 0) {  // a byte flipped (maybe into a zero: the frame splits)
      wire[random.below(static_cast<std::uint32_t>(m))] ^= std::byte{0x41};
      ++damaged;
    } else if (fate == 1) {  // bytes lost
      m -= 5;
      ++damaged;
    } else {
      ++whole;
    }
    wire[m] = std::byte{0};
    CHECK(pipe.first().write(std::span<const std::byte>(wire.data(), m + 1)) == m + 1);
    // Receive everything that came: whole frames decode, damaged ones are refused.
    for (std::size_t got = receiver.receive(g_received); got > 0;
         got = receiver.receive(g_received)) {
      CommandFrame back;
      if (decode(std::span<const std::byte>(g_received.data(), got), back) == FrameError::none) {
        UNSIGNED_LONGS_EQUAL(k, back.header.sequence);
        --whole;
      }
    }
  }
  LONGS_EQUAL(0, whole);  // every undamaged frame arrived
  CHECK(damaged > 20);
}

namespace {

// A stream that hands out at most one byte a read: every run spans many reads.
class TrickleTransport final : public wiper::hal::ByteTransport {
 public:
  explicit TrickleTransport(wiper::hal::ByteTransport& inner) : inner_(inner) {}

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override { return inner_.write(bytes); }
  std::size_t do_read(std::span<std::byte> buffer) override {
    return inner_.read(buffer.first(buffer.empty() ? 0 : 1));
  }
  wiper::hal::ByteTransport& inner_;
};

void write_bytes(wiper::hal::ByteTransport& to, std::initializer_list<std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    const std::byte one{b};
    CHECK(to.write(std::span<const std::byte>(&one, 1)) == 1);
  }
}

}  // namespace

TEST(BusStream, RunsOverManyReadsAndWhatIsRefusedIsCounted) {
  static wiper::hal::mock::BytePipe<2048> pipe;
  static CobsFrameTransport sender(pipe.first());
  static TrickleTransport trickle(pipe.second());
  static CobsFrameTransport receiver(trickle);
  StateFrame state;
  state.header.sequence = 77;
  state.position_urad[2] = -123456;
  const std::size_t n = encode(state, g_frame);
  // Idle fill, a block cut short by the delimiter, a run longer than any frame, then a frame
  // byte by byte: only the frame comes out, and each refusal is counted once.
  write_bytes(pipe.first(), {0x00, 0x00, 0x05, 0x11, 0x22, 0x00});
  for (std::size_t k = 0; k < CobsFrameTransport::kEncodedBytes + 10; ++k) {
    write_bytes(pipe.first(), {0x42});
  }
  write_bytes(pipe.first(), {0x00});
  CHECK(sender.send(std::span<const std::byte>(g_frame.data(), n)));
  std::size_t got = 0;
  for (int reads = 0; got == 0 && reads < 2000; ++reads) {
    got = receiver.receive(g_received);
  }
  UNSIGNED_LONGS_EQUAL(n, got);
  CHECK(std::memcmp(g_frame.data(), g_received.data(), n) == 0);
  UNSIGNED_LONGS_EQUAL(1, receiver.counters().frames_received);
  UNSIGNED_LONGS_EQUAL(1, receiver.counters().bad_stuffing);
  UNSIGNED_LONGS_EQUAL(1, receiver.counters().overrun);
  UNSIGNED_LONGS_EQUAL(0, receiver.receive(g_received));
  // A frame longer than the caller's buffer is refused, not cut.
  CHECK(sender.send(std::span<const std::byte>(g_frame.data(), n)));
  std::array<std::byte, 16> small{};
  for (int reads = 0; reads < 2000; ++reads) {
    UNSIGNED_LONGS_EQUAL(0, receiver.receive(small));
  }
  UNSIGNED_LONGS_EQUAL(2, receiver.counters().bad_stuffing);
}

TEST(BusStream, TheClosedLoopRunsOverTheStream) {
  static wiper::hal::mock::BytePipe<2048> pipe;
  static CobsFrameTransport board_side(pipe.first());
  static CobsFrameTransport arm_side(pipe.second());
  static FramedJointBus bus(board_side, FramedJointBus::Streams{},
                            JointLimits::uniform(2147483647, 2147483647, 200000));
  static wiper::hal::mock::IndependentJoints plant;
  static wiper::hal::mock::SimulatedJoints joints(arm_side, plant, {});
  int answered = 0;
  for (int k = 0; k < 500; ++k) {
    JointCommand command;
    command.mode = CommandMode::torque;
    command.torque_nm.fill(1.0f);
    CHECK_EQUAL(wiper::Status::ok, bus.send(command, static_cast<std::uint32_t>(k) * 1000u));
    joints.step();
    JointState state;
    answered += bus.receive(state) == Reception::accepted ? 1 : 0;
  }
  LONGS_EQUAL(500, answered);
  CHECK(joints.position_rad()[0] > 0.0f);
  // A torque the wire cannot carry is refused at the boundary, nothing sent.
  JointCommand bad;
  bad.torque_nm[3] = NAN;
  CHECK_EQUAL(wiper::Status::non_finite_input, bus.send(bad, 0));
  bad.torque_nm[3] = 3e6f;
  CHECK_EQUAL(wiper::Status::out_of_range, bus.send(bad, 0));
  UNSIGNED_LONGS_EQUAL(500, bus.sent());
}

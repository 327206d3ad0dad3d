#include <array>

#include "hal/bus/link_state_machine.hpp"
#include "hal/bus/receiver.hpp"
#include "unit_test.hpp"

namespace {

using namespace wiper::hal::bus;

constexpr std::uint16_t kStateStream = 0x0102;
constexpr std::uint32_t kSession = 0x5EC0u;

JointLimits limits() {
  return JointLimits::uniform(3000000, 2000000, 200000);
}

StateFrame state(std::uint32_t sequence, std::uint32_t sample) {
  StateFrame f;
  f.header = {MessageType::state, kStateStream, kSession, sequence, 0, 0};
  f.sample_counter = sample;
  f.joint_valid_mask = 0x7F;
  return f;
}

std::array<std::byte, kMaxFrameBytes> g_bytes;

Reception deliver(FrameReceiver<StateFrame>& receiver, const StateFrame& frame) {
  const std::size_t n = encode(frame, g_bytes);
  StateFrame out;
  return receiver.receive(std::span<const std::byte>(g_bytes.data(), n), out);
}

// Drives the machine to ACTIVE: a full window of answers, then enable.
void activate(LinkStateMachine& link) {
  LinkInputs in;
  in.answered = true;
  for (int k = 0; k < 100; ++k) {
    link.step(in);
  }
  WIPER_ASSERT(link.state() == LinkState::armed);
  in.enable_request = true;
  link.step(in);
  WIPER_ASSERT(link.state() == LinkState::active);
}

}  // namespace

TEST_GROUP(BusLink){};

TEST(BusLink, DuplicatesAndOlderFramesAreDroppedAndGapsCounted) {
  FrameReceiver<StateFrame> receiver;
  receiver.configure(kStateStream, kSession, limits());
  // libfranka's reordered case: 1, 4, 2, 3 → only 1 and 4 are taken, 2 frames lost.
  CHECK(deliver(receiver, state(1, 1)) == Reception::accepted);
  CHECK(deliver(receiver, state(4, 4)) == Reception::accepted);
  CHECK(deliver(receiver, state(2, 2)) == Reception::old);
  CHECK(deliver(receiver, state(3, 3)) == Reception::old);
  CHECK(deliver(receiver, state(4, 5)) == Reception::old);  // a duplicate sequence
  UNSIGNED_LONGS_EQUAL(4, receiver.last_sequence());
  UNSIGNED_LONGS_EQUAL(2, receiver.counters().lost);
  UNSIGNED_LONGS_EQUAL(3, receiver.counters().duplicate_or_old);
  UNSIGNED_LONGS_EQUAL(2, receiver.counters().accepted);
}

TEST(BusLink, SequenceNumbersWrapFromTheTopToZero) {
  FrameReceiver<StateFrame> receiver;
  receiver.configure(kStateStream, kSession, limits());
  CHECK(deliver(receiver, state(0xFFFFFFFEu, 1)) == Reception::accepted);
  CHECK(deliver(receiver, state(0xFFFFFFFFu, 2)) == Reception::accepted);
  CHECK(deliver(receiver, state(0u, 3)) == Reception::accepted);
  CHECK(deliver(receiver, state(2u, 4)) == Reception::accepted);
  CHECK(deliver(receiver, state(0xFFFFFFFFu, 5)) == Reception::old);
  UNSIGNED_LONGS_EQUAL(1, receiver.counters().lost);
}

TEST(BusLink, ForeignStreamsOldSessionsStaleAndOutOfRangeSamplesAreCountedApart) {
  FrameReceiver<StateFrame> receiver;
  receiver.configure(kStateStream, kSession, limits());
  StateFrame other = state(1, 1);
  other.header.data_id = 0x0201;
  CHECK(deliver(receiver, other) == Reception::foreign);
  StateFrame replay = state(1, 1);
  replay.header.session_id = kSession - 1;  // a frame from an earlier connection
  CHECK(deliver(receiver, replay) == Reception::foreign);
  CHECK(deliver(receiver, state(1, 10)) == Reception::accepted);
  CHECK(deliver(receiver, state(2, 10)) == Reception::stale);  // the sample did not advance
  StateFrame fast = state(3, 11);
  fast.velocity_urad_s[4] = 2000001;
  CHECK(deliver(receiver, fast) == Reception::out_of_range);
  StateFrame strong = state(4, 12);
  strong.torque_mnm[0] = -200001;
  CHECK(deliver(receiver, strong) == Reception::out_of_range);
  CHECK(deliver(receiver, state(5, 13)) == Reception::accepted);
  const ReceiveCounters& c = receiver.counters();
  UNSIGNED_LONGS_EQUAL(1, c.data_id);
  UNSIGNED_LONGS_EQUAL(1, c.session);
  UNSIGNED_LONGS_EQUAL(1, c.stale);
  UNSIGNED_LONGS_EQUAL(2, c.out_of_range);
  UNSIGNED_LONGS_EQUAL(2, c.accepted);
  g_bytes[10] ^= std::byte{1};  // a corrupt frame counts as such
  StateFrame out;
  CHECK(receiver.receive(std::span<const std::byte>(g_bytes.data(), kStateFrameBytes), out) ==
        Reception::corrupt);
  UNSIGNED_LONGS_EQUAL(1, receiver.counters().crc);
}

TEST(BusLink, APositionSpikeFasterThanTheVelocityLimitIsASensorGlitch) {
  FrameReceiver<StateFrame> receiver;
  receiver.configure(kStateStream, kSession, limits());  // 2 rad/s
  StateFrame a = state(1, 1);
  a.header.time_us = 1000;
  CHECK(deliver(receiver, a) == Reception::accepted);
  StateFrame b = state(2, 2);
  b.header.time_us = 2000;
  b.position_urad[2] = 2000;  // 2 mrad in 1 ms: exactly the limit
  CHECK(deliver(receiver, b) == Reception::accepted);
  StateFrame c = state(3, 3);
  c.header.time_us = 3000;
  c.position_urad[2] = 2000 + 50000;  // 50 mrad in 1 ms: 50 rad/s
  CHECK(deliver(receiver, c) == Reception::out_of_range);
  UNSIGNED_LONGS_EQUAL(1, receiver.counters().position_jump);
  StateFrame d = state(4, 4);
  d.header.time_us = 4000;
  d.position_urad[2] = 4000;  // back on track (2 ms after b)
  CHECK(deliver(receiver, d) == Reception::accepted);
}

TEST(BusLink, HoldAfterExactlyThreeMissedCyclesAndFaultAfterTwenty) {
  LinkStateMachine link;
  activate(link);
  LinkInputs in;
  in.enable_request = true;
  in.answered = false;
  link.step(in);
  link.step(in);
  CHECK(link.state() == LinkState::active);
  const LinkOutputs third = link.step(in);
  CHECK(third.state == LinkState::hold);
  CHECK(third.mode == CommandMode::hold_damp);
  UNSIGNED_LONGS_EQUAL(0, third.torque_limit_mnm);
  for (int k = 4; k < 20; ++k) {
    CHECK(link.step(in).state == LinkState::hold);
  }
  const LinkOutputs twentieth = link.step(in);
  CHECK(twentieth.state == LinkState::fault);
  CHECK(twentieth.mode == CommandMode::brake);
}

TEST(BusLink, TorqueStartsAtZeroAndRampsAfterEnable) {
  LinkStateMachine link;
  LinkInputs in;
  in.answered = true;
  for (int k = 0; k < 100; ++k) {
    CHECK(link.step(in).mode == CommandMode::torque_off);
  }
  in.enable_request = true;
  const LinkOutputs first = link.step(in);
  CHECK(first.mode == CommandMode::torque);
  LONGS_EQUAL(0, first.torque_limit_mnm);
  LONGS_EQUAL(2000, link.step(in).torque_limit_mnm);
  LONGS_EQUAL(3000, link.step(in).torque_limit_mnm);
  for (int k = 0; k < 500; ++k) {
    link.step(in);
  }
  LONGS_EQUAL(200000, link.step(in).torque_limit_mnm);
}

TEST(BusLink, RecoveryNeedsAFullWindowOfAnswersAndAReSyncedSetPoint) {
  LinkStateMachine link;
  activate(link);
  LinkInputs in;
  in.enable_request = true;
  for (int k = 0; k < 3; ++k) {
    link.step(in);  // three missed: HOLD
  }
  CHECK(link.state() == LinkState::hold);
  in.answered = true;
  for (int k = 0; k < 150; ++k) {
    CHECK(link.step(in).state == LinkState::hold);  // answering, but the set-point is stale
  }
  in.setpoint_synced = true;
  const LinkOutputs resumed = link.step(in);
  CHECK(resumed.state == LinkState::active);
  LONGS_EQUAL(0, resumed.torque_limit_mnm);  // and the torque ramps again from zero

  // Answers alone are not enough before a whole window has passed since HOLD.
  in.answered = false;
  for (int k = 0; k < 3; ++k) {
    link.step(in);
  }
  in.answered = true;
  for (int k = 0; k < 99; ++k) {
    CHECK(link.step(in).state == LinkState::hold);
  }
  CHECK(link.step(in).state == LinkState::active);
}

TEST(BusLink, AFaultIsLatchedUntilAResetEdgeWithTorqueOff) {
  LinkStateMachine link;
  activate(link);
  LinkInputs in;
  in.enable_request = true;
  in.answered = true;
  in.fault_condition = true;  // e.g. a torque sensor out of range
  CHECK(link.step(in).state == LinkState::fault);
  in.fault_condition = false;
  for (int k = 0; k < 200; ++k) {
    const LinkOutputs out = link.step(in);
    CHECK(out.state == LinkState::fault);
    CHECK(out.mode == CommandMode::brake);
    LONGS_EQUAL(0, out.torque_limit_mnm);
  }
  in.fault_reset = true;  // an edge, but torque is still requested: refused
  CHECK(link.step(in).state == LinkState::fault);
  in.enable_request = false;  // the level is still high: no new edge
  CHECK(link.step(in).state == LinkState::fault);
  in.fault_reset = false;
  link.step(in);
  in.fault_reset = true;  // a fresh edge with torque off
  CHECK(link.step(in).state == LinkState::monitoring);
}

TEST(BusLink, PoorAnswerRatesKeepTheLinkFromArmingOrDemoteIt) {
  LinkStateMachine link;
  LinkInputs in;
  for (int k = 0; k < 300; ++k) {
    in.answered = k % 10 != 0;  // 90 % answers
    link.step(in);
  }
  CHECK(link.state() == LinkState::monitoring);
  UNSIGNED_LONGS_EQUAL(90, link.answer_rate_percent());
  // 5 drops in every 100 cycles (in bursts shorter than the HOLD threshold) keep 95 %:
  // ACTIVE holds. One more drop in a window demotes it to HOLD.
  LinkStateMachine steady;
  activate(steady);
  in.enable_request = true;
  auto dropped = [](int k) {
    const int m = k % 100;
    return m == 10 || m == 11 || m == 40 || m == 41 || m == 70;
  };
  for (int k = 0; k < 1000; ++k) {
    in.answered = !dropped(k);
    CHECK(steady.step(in).state == LinkState::active);
  }
  UNSIGNED_LONGS_EQUAL(95, steady.answer_rate_percent());
  in.answered = false;
  CHECK(steady.step(in).state == LinkState::hold);
  LinkParameters bad;
  bad.fault_after_missed = 3;
  CHECK_EQUAL(wiper::Status::out_of_range, link.configure(bad));
}

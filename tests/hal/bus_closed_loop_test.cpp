// The board's side of the bus (BoardLink: FramedJointBus + LinkStateMachine) against the
// simulated joints, closed loop, cycle by cycle on a fake clock, with and without the chaos
// decorator between them.
#include <array>
#include <cmath>

#include "hal/bus/board_link.hpp"
#include "hal/bus/joint_bus.hpp"
#include "hal/bus/link_state_machine.hpp"
#include "hal/mock/chaos_transport.hpp"
#include "hal/mock/frame_pipe.hpp"
#include "hal/mock/joint_plant.hpp"
#include "hal/mock/simulated_joints.hpp"
#include "unit_test.hpp"

namespace {

using namespace wiper::hal::bus;
using wiper::hal::mock::ChaosOptions;
using wiper::hal::mock::JointFault;
using wiper::hal::mock::SimulatedJoints;

// The bench on independent joints, with the brakes open while the torque is off (so a lost
// link shows in the joints' own reactions), and one torque for all. A cycle: the board sends
// within the link's present mode and limit, the joints step and answer, the board takes the
// answer and steps its link.
struct Loop {
  explicit Loop(const ChaosOptions& to_arm_options = {}, const ChaosOptions& to_board_options = {})
      : to_arm(pipe.first(), to_arm_options),
        to_board(pipe.second(), to_board_options),
        link(to_arm),
        joints(to_board, plant, SimulatedJoints::Parameters{}) {}

  // `torque_off`: the board sends torque off whatever the link's mode (as the control loop
  // does after a fault: the arm clears its own fault only at a reset edge with torque off).
  LinkOutputs cycle(float torque_nm, bool enable = true, bool reset = false,
                    bool torque_off = false) {
    std::array<float, kJoints> torque{};
    torque.fill(torque_nm);
    WIPER_ASSERT(link.send(torque, torque_off) == wiper::Status::ok);  // finite torques go out
    joints.step();
    link.begin_cycle(
        {.enable = enable, .fault_reset = reset, .hold = false, .setpoint_synced = true});
    return link.outputs();
  }

  wiper::hal::mock::FramePipe<8> pipe;
  wiper::hal::mock::ChaosTransport to_arm;
  wiper::hal::mock::ChaosTransport to_board;
  BoardLink link;
  wiper::hal::mock::IndependentJoints plant;
  SimulatedJoints joints;
};

}  // namespace

TEST_GROUP(BusClosedLoop){};

TEST(BusClosedLoop, TheLinkArmsActivatesAndTorqueMovesTheJoints) {
  static Loop loop;
  for (int k = 0; k < 100; ++k) {
    loop.cycle(0.0f, false);
  }
  CHECK(loop.link.state() == LinkState::armed);
  for (int k = 0; k < 300; ++k) {
    loop.cycle(2.0f);
  }
  CHECK(loop.link.state() == LinkState::active);
  // The ramp limits the first cycles (0, then 2, 3 … N·m·1e-3 steps), then 2 N·m holds: every
  // joint turns the same way.
  DOUBLES_EQUAL(2.0, static_cast<double>(loop.joints.applied_torque_nm()[0]), 1e-3);
  UNSIGNED_LONGS_EQUAL(
      0, loop.link.bus().round_trip_frames());  // the arm answered this cycle's command
  CHECK(loop.joints.position_rad()[6] > 0.0f);
  UNSIGNED_LONGS_EQUAL(0, loop.link.bus().counters().crc + loop.link.bus().counters().lost);
}

TEST(BusClosedLoop, LosingTheArmsAnswersHoldsTheBoardAtThreeAndFaultsItAtTwenty) {
  static Loop loop;
  for (int k = 0; k < 200; ++k) {
    loop.cycle(1.0f);
  }
  CHECK(loop.link.state() == LinkState::active);
  ChaosOptions cut;
  cut.drop_per_mille = 1000;
  loop.to_board.set_options(cut);
  loop.cycle(1.0f);
  loop.cycle(1.0f);
  CHECK(loop.link.state() == LinkState::active);
  CHECK(loop.cycle(1.0f).state == LinkState::hold);
  for (int k = 4; k < 20; ++k) {
    CHECK(loop.cycle(1.0f).state == LinkState::hold);
  }
  CHECK(loop.cycle(1.0f).state == LinkState::fault);
  // Answers again: the board stays latched and sends no torque until a reset edge with
  // torque off; then it starts over from MONITORING.
  loop.to_board.set_options({});
  for (int k = 0; k < 50; ++k) {
    CHECK(loop.cycle(1.0f).mode == CommandMode::brake);
  }
  loop.cycle(0.0f, false, false);
  CHECK(loop.cycle(0.0f, false, true).state == LinkState::monitoring);
}

TEST(BusClosedLoop, LosingTheCommandsDampsTheJointsAtThreeAndBrakesThemAtTwenty) {
  static Loop loop;
  for (int k = 0; k < 200; ++k) {
    loop.cycle(1.0f);
  }
  ChaosOptions cut;
  cut.drop_per_mille = 1000;
  loop.to_arm.set_options(cut);
  loop.cycle(1.0f);
  loop.cycle(1.0f);
  CHECK(!loop.joints.damping());
  loop.cycle(1.0f);
  CHECK(loop.joints.damping());  // the joints' own watchdog, no bus needed
  for (int k = 4; k < 20; ++k) {
    loop.cycle(1.0f);
    CHECK(!loop.joints.braked());
  }
  loop.cycle(1.0f);
  CHECK(loop.joints.braked());
  CHECK(loop.joints.fault() == JointFault::communication_loss);
}

TEST(BusClosedLoop, AFaultTheArmReportsFaultsTheBoardAndOneResetClearsBoth) {
  static Loop loop;
  for (int k = 0; k < 200; ++k) {
    loop.cycle(1.0f);
  }
  CHECK(loop.link.state() == LinkState::active);
  loop.joints.inject_fault(JointFault::drive);
  loop.cycle(1.0f);  // the arm brakes and says why in this cycle's answer
  CHECK(loop.link.state() == LinkState::fault);
  for (int k = 0; k < 30; ++k) {
    CHECK(loop.cycle(1.0f).mode == CommandMode::brake);  // no torque from the next cycle on
  }
  CHECK(loop.joints.fault() == JointFault::drive);
  // One reset edge with torque off: the board's link takes it on the answer that still reports
  // the fault, its next command carries it to the arm, which clears its fault there, and the
  // board leaves FAULT on the answer that says so.
  loop.cycle(0.0f, false, false, true);
  CHECK(loop.cycle(0.0f, false, true, true).state == LinkState::fault);
  CHECK(loop.joints.fault() == JointFault::drive);
  CHECK(loop.cycle(0.0f, false, true, true).state == LinkState::monitoring);
  CHECK(loop.joints.fault() == JointFault::none);
  // A fault that outlives the reset's window keeps the board latched: here the arm keeps it
  // (its reset needs torque off, and the board sends the link's brake), then drops it only
  // after the 20 cycles; without a new edge the board stays in FAULT.
  static Loop stuck;
  for (int k = 0; k < 200; ++k) {
    stuck.cycle(1.0f);
  }
  stuck.joints.inject_fault(JointFault::drive);
  stuck.cycle(1.0f);
  stuck.cycle(0.0f, false, false);
  for (int k = 0; k < 22; ++k) {
    CHECK(stuck.cycle(0.0f, false, true).state == LinkState::fault);
  }
  CHECK(stuck.joints.fault() == JointFault::drive);
  stuck.joints.inject_fault(JointFault::none);
  for (int k = 0; k < 10; ++k) {
    CHECK(stuck.cycle(0.0f, false, true).state == LinkState::fault);
  }
}

TEST(BusClosedLoop, AStalledArmsStaleAnswersHoldTheBoardAtThreeWithoutAFault) {
  static Loop loop;
  for (int k = 0; k < 200; ++k) {
    loop.cycle(1.0f);
  }
  CHECK(loop.link.state() == LinkState::active);
  loop.joints.stall(10);  // frozen sensors: answers go on, their sample counter does not
  loop.cycle(1.0f);
  loop.cycle(1.0f);
  CHECK(loop.link.state() == LinkState::active);
  CHECK(loop.cycle(1.0f).state == LinkState::hold);
  for (int k = 3; k < 10; ++k) {
    CHECK(loop.cycle(1.0f).state == LinkState::hold);
  }
  UNSIGNED_LONGS_EQUAL(10, loop.link.bus().counters().stale);
  for (int k = 0; k < 300; ++k) {
    loop.cycle(1.0f);
  }
  CHECK(loop.link.state() == LinkState::active);  // back after a whole window of answers
}

TEST(BusClosedLoop, ChaosOnBothWaysIsCountedAndNeverCommandsTorqueOutsideActive) {
  ChaosOptions to_arm;
  to_arm.seed = 11;
  to_arm.drop_per_mille = 5;
  to_arm.duplicate_per_mille = 5;
  to_arm.reorder_per_mille = 5;
  to_arm.flip_per_mille = 5;
  to_arm.flip_bits = 3;
  to_arm.truncate_per_mille = 2;
  ChaosOptions to_board = to_arm;
  to_board.seed = 12;
  to_board.delay_per_mille = 2;
  to_board.burst_per_mille = 1;
  to_board.replay_per_mille = 5;
  static Loop loop(to_arm, to_board);
  std::array<std::byte, kStateFrameBytes> old{};
  StateFrame stale;
  stale.header = {MessageType::state, 0x0102, 1, 1, 0, 0};
  stale.joint_valid_mask = 0x7F;
  loop.to_board.keep_for_replay(std::span<const std::byte>(old.data(), encode(stale, old)));
  int active = 0;
  int holds = 0;
  LinkState before = LinkState::init;
  for (int k = 0; k < 5000; ++k) {
    const LinkOutputs out = loop.cycle(0.5f);
    active += out.state == LinkState::active ? 1 : 0;
    holds += out.state == LinkState::hold && before == LinkState::active ? 1 : 0;
    before = out.state;
    CHECK(out.mode != CommandMode::torque || out.state == LinkState::active);
    CHECK(out.state != LinkState::fault);
  }
  // About 2 % of cycles missed: bursts and poor windows hold the link a few times (each for
  // at least a window), and it comes back every time.
  CHECK(holds >= 2);
  CHECK(active > 3000);
  CHECK(loop.link.state() == LinkState::active);
  const ReceiveCounters& board = loop.link.bus().counters();
  const ReceiveCounters& arm = loop.joints.counters();
  CHECK(board.crc + board.length > 0);
  CHECK(board.duplicate_or_old > 0);  // replays of the old frame, duplicates, reorders
  CHECK(board.lost > 0);
  CHECK(arm.crc + arm.length > 0);
  CHECK(arm.duplicate_or_old > 0);
  CHECK(loop.to_arm.counters().flipped > 0);
  CHECK(loop.to_board.counters().replayed > 0);
}

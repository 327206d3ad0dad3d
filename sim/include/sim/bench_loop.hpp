#pragma once

#include "hal/bus/board_link.hpp"
#include "hal/mock/chaos_transport.hpp"
#include "hal/mock/frame_pipe.hpp"
#include "hal/mock/joint_plant.hpp"
#include "hal/mock/simulated_joints.hpp"

namespace wiper::sim {

/// The bench's wiring: the board's side of the bus (hal::bus::BoardLink) on an in-memory frame
/// pipe, through a chaos decorator each way, to the simulated joints driving a plant. The board
/// drives `link()` (the control loop does); step_arm() is the arm's side of the cycle.
class BenchLoop {
 public:
  /// `to_arm` and `to_board` seed and set the chaos decorators of each direction (none by
  /// default).
  explicit BenchLoop(hal::mock::JointPlant& plant,
                     const hal::mock::SimulatedJoints::Parameters& joints = arm_joints(),
                     const hal::mock::ChaosOptions& to_arm = {},
                     const hal::mock::ChaosOptions& to_board = {})
      : board_chaos_(pipe_.first(), to_arm),
        arm_chaos_(pipe_.second(), to_board),
        link_(board_chaos_),
        joints_(arm_chaos_, plant, joints) {}

  /// Simulated joints with brakes while torque is off, as on the arm.
  static hal::mock::SimulatedJoints::Parameters arm_joints() {
    hal::mock::SimulatedJoints::Parameters p;
    p.brake_when_torque_off = true;
    return p;
  }

  /// The arm's side of one cycle: the joints take the board's command, the plant steps, they
  /// answer.
  void step_arm() { joints_.step(); }

  hal::bus::BoardLink& link() { return link_; }
  const hal::bus::BoardLink& link() const { return link_; }
  hal::mock::ChaosTransport& to_arm() { return board_chaos_; }
  hal::mock::ChaosTransport& to_board() { return arm_chaos_; }
  const hal::mock::SimulatedJoints& joints() const { return joints_; }

 private:
  hal::mock::FramePipe<8> pipe_;
  hal::mock::ChaosTransport board_chaos_;
  hal::mock::ChaosTransport arm_chaos_;
  hal::bus::BoardLink link_;
  hal::mock::SimulatedJoints joints_;
};

}  // namespace wiper::sim

#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "hal/bus/chaos_transport.hpp"
#include "hal/bus/frame_pipe.hpp"
#include "hal/bus/joint_bus.hpp"
#include "hal/bus/link_state_machine.hpp"
#include "hal/mock/simulated_joints.hpp"

namespace wiper::hal::mock {

/// The board's bus stack (FramedJointBus + LinkStateMachine) wired through chaos decorators to
/// the simulated joints driving a plant: the whole bus in one object, one 1 ms cycle per call,
/// on a fake clock. The controller reads the state, computes a torque, and calls cycle().
class BenchLoop {
 public:
  /// `to_arm` and `to_board` seed and set the chaos decorators of each direction (none by
  /// default).
  explicit BenchLoop(JointPlant& plant, const SimulatedJoints::Parameters& joints = arm_joints(),
                     const bus::ChaosOptions& to_arm = {}, const bus::ChaosOptions& to_board = {})
      : board_chaos_(pipe_.first(), to_arm),
        arm_chaos_(pipe_.second(), to_board),
        bus_(board_chaos_, bus::FramedJointBus::Streams{},
             bus::JointLimits::uniform(2147483647, 2147483647, 200000)),
        joints_(arm_chaos_, plant, joints) {}

  /// Simulated joints with brakes while torque is off, as on the arm.
  static SimulatedJoints::Parameters arm_joints() {
    SimulatedJoints::Parameters p;
    p.brake_when_torque_off = true;
    return p;
  }

  /// Sends `torque_nm` (clamped to the link's present limit) in the link's mode, lets the arm
  /// step and answer, receives its state and steps the link. Returns the link's outputs; the
  /// state is in state() (the last one accepted).
  bus::LinkOutputs cycle(const std::array<float, bus::kJoints>& torque_nm, bool enable,
                         bool hold_request = false, bool reset = false) {
    bus::JointCommand command;
    command.mode = outputs_.mode;
    command.enable_request = enable;
    command.fault_reset = reset;
    const float limit = static_cast<float>(outputs_.torque_limit_mnm) * 1e-3f;
    for (std::size_t j = 0; j < bus::kJoints; ++j) {
      command.torque_nm[j] = outputs_.mode == bus::CommandMode::torque
                                 ? std::fmax(-limit, std::fmin(limit, torque_nm[j]))
                                 : 0.0f;
    }
    sent_ = command.torque_nm;
    (void)bus_.send(command, time_us_);
    joints_.step();
    bus::LinkInputs in;
    in.answered = bus_.receive(state_) == bus::Reception::accepted;
    in.enable_request = enable;
    in.hold_request = hold_request;
    in.fault_reset = reset;
    in.setpoint_synced = true;
    outputs_ = link_.step(in);
    time_us_ += 1000;
    return outputs_;
  }

  const bus::JointState& state() const { return state_; }
  const bus::LinkOutputs& outputs() const { return outputs_; }
  /// The torque that went on the wire last cycle (after the link's clamp).
  const std::array<float, bus::kJoints>& sent_torque_nm() const { return sent_; }
  bus::ChaosTransport& to_arm() { return board_chaos_; }
  bus::ChaosTransport& to_board() { return arm_chaos_; }
  const bus::FramedJointBus& bus() const { return bus_; }
  const SimulatedJoints& joints() const { return joints_; }
  const bus::LinkStateMachine& link() const { return link_; }

 private:
  bus::FramePipe<8> pipe_;
  bus::ChaosTransport board_chaos_;
  bus::ChaosTransport arm_chaos_;
  bus::FramedJointBus bus_;
  SimulatedJoints joints_;
  bus::LinkStateMachine link_;
  bus::LinkOutputs outputs_{};
  bus::JointState state_{};
  std::array<float, bus::kJoints> sent_{};
  std::uint32_t time_us_ = 0;
};

}  // namespace wiper::hal::mock

#pragma once

#include <array>
#include <cstdint>

#include "algo/core/status.hpp"
#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"
#include "hal/bus/joint_bus.hpp"
#include "hal/bus/link_state_machine.hpp"

namespace wiper::hal::bus {

/// The board's side of the joint-torque bus, one control cycle at a time (docs/bus-protocol.md):
/// begin_cycle() takes the newest state the arm sent and steps the link state machine on it;
/// send() puts this cycle's command on the wire within the link's envelope. The control loop
/// (algo/control/control_loop.hpp) drives it; its clock counts cycles, 1000 µs each.
class BoardLink {
 public:
  /// What the board asks of the link this cycle.
  struct Requests {
    bool enable = false;           ///< the operator wants torque
    bool fault_reset = false;      ///< the reset signal (its rising edge counts)
    bool hold = false;             ///< the application asks for HOLD (a stop, overruns)
    bool setpoint_synced = false;  ///< the controller's set-point was re-synced to the pose
  };

  /// The JTB v1 bus on `transport` with the board's stream ids, session `session_id` (another
  /// one at each boot: the arm opens a session only on a torque-off frame, and drops frames of
  /// its session that are not later than the last) and the wire's range limits, the link with
  /// its default parameters.
  explicit BoardLink(FrameTransport& transport, std::uint32_t session_id = 1);

  /// The link state machine's refusals pass through (it keeps its parameters then).
  Status configure(const LinkParameters& parameters) { return machine_.configure(parameters); }

  /// Receives ahead of the cycle (lock-step pacing): true once an answer to the last command
  /// is in; begin_cycle() then uses it.
  bool poll_answer();

  /// Starts a cycle: the newest state received (or the one poll_answer() took) and the link's
  /// verdict on it and on `requests`.
  void begin_cycle(const Requests& requests);

  /// Ends the cycle: sends `torque_nm` within the link's present torque limit (the ramp after
  /// enable is a documented envelope, not a hidden clamp) when the link commands torque, no
  /// torque otherwise; `torque_off` sends torque off whatever the link's mode (a fault the
  /// board itself found). non_finite_input for a NaN/Inf torque, and the bus's errors: nothing
  /// is sent then.
  Status send(const std::array<float, kJoints>& torque_nm, bool torque_off);

  bool answered() const { return answered_; }  ///< a valid, fresh state arrived this cycle
  bool active() const { return outputs_.state == LinkState::active; }
  bool fault() const { return outputs_.state == LinkState::fault; }
  LinkState state() const { return outputs_.state; }
  const LinkOutputs& outputs() const { return outputs_; }
  /// The last state accepted.
  const JointState& joints() const { return joints_; }
  const std::array<float, kJoints>& position_rad() const { return joints_.position_rad; }
  const std::array<float, kJoints>& velocity_rad_s() const { return joints_.velocity_rad_s; }
  const std::array<float, kJoints>& applied_torque_nm() const { return joints_.applied_torque_nm; }
  /// What the joints' link-side torque sensors read (the drives' friction is not in it).
  const std::array<float, kJoints>& sensed_torque_nm() const { return joints_.torque_nm; }
  /// The torque the last command carried (after the envelope).
  const std::array<float, kJoints>& sent_torque_nm() const { return sent_; }
  /// This cycle's stamp on the command (bus clock, µs).
  std::uint32_t time_us() const { return time_us_; }
  const FramedJointBus& bus() const { return bus_; }
  const LinkStateMachine& machine() const { return machine_; }

 private:
  FramedJointBus bus_;
  LinkStateMachine machine_;
  LinkOutputs outputs_{};
  Requests requests_{};
  JointState joints_{};
  std::array<float, kJoints> sent_{};
  std::uint32_t time_us_ = 0;
  std::uint32_t next_time_us_ = 0;
  bool answered_ = false;
  bool answer_pending_ = false;
};

}  // namespace wiper::hal::bus

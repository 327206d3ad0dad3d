#include "hal/bus/joint_bus.hpp"

#include <cmath>

namespace wiper::hal::bus {

Status torque_to_wire(float newton_metres, std::int32_t& milli_newton_metres) {
  if (!std::isfinite(newton_metres)) {
    return Status::non_finite_input;
  }
  // In float: the board's FPU is single precision (double is a library call per operation,
  // ~250 instructions a joint on a Cortex-M4), and the wire's 1 mN·m is far above float's
  // resolution at any torque a joint can take. 2.1e9 mN·m: the largest float below 2^31.
  const float mnm = newton_metres * 1000.0f;
  if (!(std::fabs(mnm) <= 2147483520.0f)) {
    return Status::out_of_range;
  }
  milli_newton_metres = static_cast<std::int32_t>(std::lroundf(mnm));
  return Status::ok;
}

float torque_from_wire(std::int32_t milli_newton_metres) {
  return static_cast<float>(milli_newton_metres) * 1e-3f;
}

float angle_from_wire(std::int32_t micro_radians) {
  return static_cast<float>(micro_radians) * 1e-6f;
}

Status FramedJointBus::do_send(const JointCommand& command, std::uint32_t time_us) {
  CommandFrame frame;
  for (std::size_t j = 0; j < kJoints; ++j) {
    WIPER_TRY(torque_to_wire(command.torque_nm[j], frame.torque_mnm[j]));
  }
  frame.header = {MessageType::command, streams_.command_data_id,  streams_.session_id,
                  sequence_ + 1,        receiver_.last_sequence(), time_us};
  frame.mode = command.mode;
  frame.enable_request = command.enable_request;
  frame.fault_reset = command.fault_reset;
  std::array<std::byte, kCommandFrameBytes> bytes{};
  const std::size_t size = encode(frame, bytes);
  ++sequence_;
  (void)transport_.send(std::span<const std::byte>(bytes.data(), size));  // a lost frame is a
                                                                          // missed cycle
  return Status::ok;
}

Reception FramedJointBus::do_receive(JointState& state) {
  std::array<std::byte, kMaxFrameBytes> bytes{};
  Reception best = Reception::none;
  bool any = false;
  StateFrame frame;
  for (std::size_t n = transport_.receive(bytes); n > 0; n = transport_.receive(bytes)) {
    StateFrame candidate;
    const Reception r = receiver_.receive(std::span<const std::byte>(bytes.data(), n), candidate);
    if (r == Reception::accepted) {
      frame = candidate;
      any = true;
    } else if (!any) {
      best = r;
    }
  }
  if (!any) {
    return best;
  }
  round_trip_ = sequence_ - frame.header.ack_sequence;  // wrap-safe
  for (std::size_t j = 0; j < kJoints; ++j) {
    state.position_rad[j] = angle_from_wire(frame.position_urad[j]);
    state.velocity_rad_s[j] = angle_from_wire(frame.velocity_urad_s[j]);
    state.torque_nm[j] = torque_from_wire(frame.torque_mnm[j]);
    state.applied_torque_nm[j] = torque_from_wire(frame.applied_torque_mnm[j]);
  }
  state.drive_state = frame.drive_state;
  state.fault_code = frame.fault_code;
  state.status_flags = frame.status_flags;
  state.joint_valid_mask = frame.joint_valid_mask;
  state.time_us = frame.header.time_us;
  return Reception::accepted;
}

}  // namespace wiper::hal::bus

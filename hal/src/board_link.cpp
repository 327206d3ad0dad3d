#include "hal/bus/board_link.hpp"

#include <cmath>

namespace wiper::hal::bus {
namespace {

// The board's streams, and wire limits that refuse only what the 32-bit fields cannot carry
// and torques beyond 200 N·m (the link's own limit is lower: LinkParameters).
constexpr std::int32_t kAnyAngle = 2147483647;
constexpr std::int32_t kTorqueMaxMnm = 200000;

}  // namespace

BoardLink::BoardLink(FrameTransport& transport, std::uint32_t session_id)
    : bus_(transport, FramedJointBus::Streams{.session_id = session_id},
           JointLimits::uniform(kAnyAngle, kAnyAngle, kTorqueMaxMnm)) {}

bool BoardLink::poll_answer() {
  if (!answer_pending_) {
    answer_pending_ = bus_.receive(joints_) == Reception::accepted;
  }
  return answer_pending_;
}

void BoardLink::begin_cycle(const Requests& requests) {
  answered_ = answer_pending_ || bus_.receive(joints_) == Reception::accepted;
  answer_pending_ = false;
  requests_ = requests;
  time_us_ = next_time_us_;
  next_time_us_ += 1000;
  LinkInputs in;
  in.answered = answered_;
  in.enable_request = requests.enable;
  in.fault_reset = requests.fault_reset;
  in.hold_request = requests.hold;
  in.setpoint_synced = requests.setpoint_synced;
  // The arm's own fault report (docs/bus-protocol.md, "Link states"): torque off until reset.
  in.fault_condition = answered_ && joints_.fault_code != 0;
  outputs_ = machine_.step(in);
}

Status BoardLink::send(const std::array<float, kJoints>& torque_nm, bool torque_off) {
  JointCommand command;
  command.mode = torque_off ? CommandMode::torque_off : outputs_.mode;
  command.enable_request = requests_.enable;
  command.fault_reset = requests_.fault_reset;
  for (const float torque : torque_nm) {
    if (!std::isfinite(torque)) {
      return Status::non_finite_input;  // never clamped into a torque: nothing is sent
    }
  }
  if (command.mode == CommandMode::torque) {
    const float limit = static_cast<float>(outputs_.torque_limit_mnm) * 1e-3f;
    for (std::size_t j = 0; j < kJoints; ++j) {
      command.torque_nm[j] = std::fmax(-limit, std::fmin(limit, torque_nm[j]));
    }
  }
  sent_ = command.torque_nm;
  return bus_.send(command, time_us_);
}

}  // namespace wiper::hal::bus

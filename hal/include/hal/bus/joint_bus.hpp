#pragma once

#include <array>
#include <cstdint>

#include "algo/core/status.hpp"
#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"
#include "hal/bus/receiver.hpp"

namespace wiper::hal::bus {

/// One cycle's command in SI units, as the controller computes it.
struct JointCommand {
  CommandMode mode = CommandMode::torque_off;
  bool enable_request = false;
  bool fault_reset = false;
  std::array<float, kJoints> torque_nm{};
};

/// One cycle's state in SI units.
struct JointState {
  std::array<float, kJoints> position_rad{};
  std::array<float, kJoints> velocity_rad_s{};
  std::array<float, kJoints> torque_nm{};
  std::array<float, kJoints> applied_torque_nm{};
  std::uint8_t drive_state = 0;
  std::uint8_t fault_code = 0;
  std::uint16_t status_flags = 0;
  std::uint8_t joint_valid_mask = 0;
  std::uint32_t time_us = 0;  ///< the arm's clock when it sampled
};

/// The board's side of the joint-torque bus: per cycle, send a command and receive a state.
class JointBus {
 public:
  /// non_finite_input for a NaN/Inf torque, out_of_range beyond the wire's range; nothing is
  /// sent then.
  Status send(const JointCommand& command, std::uint32_t time_us) {
    return do_send(command, time_us);
  }
  /// The newest valid state received since the last call (Reception::accepted), or why none.
  Reception receive(JointState& state) { return do_receive(state); }

 protected:
  JointBus() = default;
  ~JointBus() = default;
  JointBus(const JointBus&) = delete;
  JointBus& operator=(const JointBus&) = delete;

 private:
  virtual Status do_send(const JointCommand& command, std::uint32_t time_us) = 0;
  virtual Reception do_receive(JointState& state) = 0;
};

/// SI ↔ wire conversions at the HAL boundary: floats are checked for finiteness here.
Status torque_to_wire(float newton_metres, std::int32_t& milli_newton_metres);
float torque_from_wire(std::int32_t milli_newton_metres);
float angle_from_wire(std::int32_t micro_radians);

/// The JointBus over JTB v1 frames on a FrameTransport: numbers the frames, acknowledges the
/// arm's, applies the receiver rules to every state frame that arrives.
class FramedJointBus final : public JointBus {
 public:
  struct Streams {
    std::uint16_t command_data_id = 0x0101;
    std::uint16_t state_data_id = 0x0102;
    std::uint32_t session_id = 1;
  };

  FramedJointBus(FrameTransport& transport, const Streams& streams, const JointLimits& limits)
      : transport_(transport), streams_(streams) {
    receiver_.configure(streams.state_data_id, streams.session_id, limits);
  }

  const ReceiveCounters& counters() const { return receiver_.counters(); }
  std::uint32_t sent() const { return sequence_; }
  /// Commands sent since the one the newest state acknowledged (its ack_sequence): the round
  /// trip in cycles, 0 when the arm answered the last command (0xFFFFFFFF before any answer).
  std::uint32_t round_trip_frames() const { return round_trip_; }

 private:
  Status do_send(const JointCommand& command, std::uint32_t time_us) override;
  Reception do_receive(JointState& state) override;

  FrameTransport& transport_;
  Streams streams_;
  FrameReceiver<StateFrame> receiver_;
  std::uint32_t sequence_ = 0;
  std::uint32_t round_trip_ = 0xFFFFFFFFu;
};

}  // namespace wiper::hal::bus

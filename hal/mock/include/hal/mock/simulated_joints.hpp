#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"
#include "hal/bus/receiver.hpp"
#include "hal/mock/joint_plant.hpp"

namespace wiper::hal::mock {

/// Fault codes the simulated joints report.
/// The fault the arm reports in its state frames (`fault_code`): its own watchdog's latch, or a
/// drive's fault (over-current, encoder, … injected by a test or a bench line).
enum class JointFault : std::uint8_t { none = 0, communication_loss = 1, drive = 2 };

/// The arm's side of the joint-torque bus, for host tests: it receives command frames, drives
/// a JointPlant (IndependentJoints, or the rigid-body SimulatedArm) and answers each step with
/// a state frame. Its own watchdog is
/// local, as on a real arm: 3 missed commands → joint damping, 20 → brakes and a latched
/// communication-loss fault, cleared by a fault_reset edge with torque off. It adopts the
/// session of the first command; a torque-off command of another session (a master that
/// reconnected) starts that session with torque off, any other frame of another session is
/// dropped. Exact and clock-free: one step() per cycle of `dt_s`.
class SimulatedJoints {
 public:
  struct Parameters {
    std::uint16_t command_data_id = 0x0101;
    std::uint16_t state_data_id = 0x0102;
    float dt_s = 0.001f;
    float damping_nm_s = 5.0f;        ///< joint-local damping in HOLD_DAMP
    float max_torque_nm = 176.0f;     ///< the joints' own clamp
    float max_torque_step_nm = 1.0f;  ///< the joints' own rate limit per cycle
    std::uint32_t hold_after_missed = 3;
    std::uint32_t fault_after_missed = 20;
    /// Torque off engages the brakes (a real arm's behaviour; the bus tests leave them open).
    bool brake_when_torque_off = false;
  };

  SimulatedJoints(bus::FrameTransport& transport, JointPlant& plant, const Parameters& parameters)
      : transport_(transport),
        plant_(plant),
        parameters_(parameters),
        limits_(bus::JointLimits::uniform(2147483647, 2147483647, 200000)) {}

  /// One cycle: take the commands that arrived, move the joints, send the state.
  void step() { cycle(receive_all()); }

  /// Lock-step pacing (a peer whose clock is not ours, e.g. firmware in QEMU): a cycle happens
  /// only when a command frame has arrived; returns whether one did.
  bool step_when_commanded() {
    std::size_t frames = 0;
    const bool fresh = receive_all(&frames);
    if (frames == 0) {
      return false;
    }
    cycle(fresh);
    return true;
  }

 private:
  bool receive_all(std::size_t* frames = nullptr) {
    bool fresh = false;
    std::array<std::byte, bus::kMaxFrameBytes> bytes{};
    for (std::size_t n = transport_.receive(bytes); n > 0; n = transport_.receive(bytes)) {
      fresh = take(std::span<const std::byte>(bytes.data(), n)) || fresh;
      if (frames != nullptr) {
        ++*frames;
      }
    }
    return fresh;
  }

  void cycle(bool fresh) {
    missed_ = fresh ? 0 : missed_ + 1;
    if (missed_ >= parameters_.fault_after_missed && fault_ == JointFault::none && ever_heard_) {
      fault_ = JointFault::communication_loss;
    }
    const bool reset_edge = command_.fault_reset && !reset_level_;
    reset_level_ = command_.fault_reset;
    if (fault_ != JointFault::none && reset_edge && command_.mode == bus::CommandMode::torque_off &&
        missed_ == 0) {
      fault_ = JointFault::none;
    }
    if (stalled_cycles_ > 0) {
      --stalled_cycles_;
      send_state(false);
      return;
    }
    move();
    send_state();
  }

 public:
  const std::array<float, bus::kJoints>& position_rad() const { return plant_.position_rad(); }
  const std::array<float, bus::kJoints>& applied_torque_nm() const { return applied_; }
  JointFault fault() const { return fault_; }
  /// A fault of the arm's own (a drive's): it brakes and reports it until a reset edge with
  /// torque off clears it, as it clears its communication-loss latch.
  void inject_fault(JointFault fault) { fault_ = fault; }
  /// A stalled arm for `cycles` cycles: its sensors freeze (the sample counter and the joints
  /// stand still) while it goes on answering, so the board sees stale states.
  void stall(std::uint32_t cycles) { stalled_cycles_ = cycles; }
  bool braked() const { return braked_; }
  bool damping() const { return damping_; }
  const bus::ReceiveCounters& counters() const { return receiver_.counters(); }
  /// The board's clock in the last command accepted (its 1 ms tick count × 1000 on the board).
  std::uint32_t command_time_us() const { return command_.header.time_us; }

 private:
  bool take(std::span<const std::byte> bytes) {
    bus::CommandFrame frame;
    if (bus::decode(bytes, frame) != bus::FrameError::none) {
      (void)receiver_.receive(bytes, frame);  // counts the cause
      return false;
    }
    // A master (re)connects with torque off: only such a frame opens a new session, so a
    // replayed frame of an old session cannot command torque (it is counted and dropped).
    if (!ever_heard_ ||
        (frame.header.session_id != session_ && frame.mode == bus::CommandMode::torque_off)) {
      if (ever_heard_) {
        command_ = bus::CommandFrame{};  // a new session: back to torque off
      }
      session_ = frame.header.session_id;
      receiver_.configure(parameters_.command_data_id, session_, limits_);
      ever_heard_ = true;
    }
    bus::CommandFrame accepted;
    if (receiver_.receive(bytes, accepted) != bus::Reception::accepted) {
      return false;
    }
    command_ = accepted;
    last_master_sequence_ = accepted.header.sequence;
    return true;
  }

  void move() {
    const bool comm_hold = missed_ >= parameters_.hold_after_missed;
    braked_ = fault_ != JointFault::none || command_.mode == bus::CommandMode::brake ||
              (parameters_.brake_when_torque_off && command_.mode == bus::CommandMode::torque_off);
    damping_ = !braked_ && (comm_hold || command_.mode == bus::CommandMode::hold_damp);
    const JointPlant::Joints& dq = plant_.velocity_rad_s();
    for (std::size_t j = 0; j < bus::kJoints; ++j) {
      float target = 0.0f;
      if (damping_) {
        target = -parameters_.damping_nm_s * dq[j];
      } else if (!braked_ && command_.mode == bus::CommandMode::torque) {
        target = static_cast<float>(command_.torque_mnm[j]) * 1e-3f;
      }
      target = std::fmax(-parameters_.max_torque_nm, std::fmin(parameters_.max_torque_nm, target));
      const float step = parameters_.max_torque_step_nm;
      applied_[j] = std::fmax(applied_[j] - step, std::fmin(applied_[j] + step, target));
      if (braked_) {
        applied_[j] = 0.0f;
      }
    }
    if (braked_) {
      plant_.brake();
    } else {
      plant_.advance(applied_, parameters_.dt_s);
    }
  }

  void send_state(bool fresh_sample = true) {
    bus::StateFrame frame;
    frame.header = {bus::MessageType::state,
                    parameters_.state_data_id,
                    session_,
                    ++sequence_,
                    last_master_sequence_,
                    cycle_ * 1000u};
    cycle_ += fresh_sample ? 1 : 0;
    frame.sample_counter = cycle_;
    frame.fault_code = static_cast<std::uint8_t>(fault_);
    frame.status_flags = static_cast<std::uint16_t>(
        (braked_ ? 1u : 0u) | (missed_ >= parameters_.hold_after_missed ? 8u : 0u));
    const JointPlant::Joints& q = plant_.position_rad();
    const JointPlant::Joints& dq = plant_.velocity_rad_s();
    const JointPlant::Joints& sensed = plant_.sensed_torque_nm();
    for (std::size_t j = 0; j < bus::kJoints; ++j) {
      frame.position_urad[j] = static_cast<std::int32_t>(std::lround(q[j] * 1e6f));
      frame.velocity_urad_s[j] = static_cast<std::int32_t>(std::lround(dq[j] * 1e6f));
      frame.torque_mnm[j] = static_cast<std::int32_t>(std::lround(sensed[j] * 1e3f));
      frame.applied_torque_mnm[j] = static_cast<std::int32_t>(std::lround(applied_[j] * 1e3f));
    }
    frame.joint_valid_mask = 0x7F;
    std::array<std::byte, bus::kStateFrameBytes> bytes{};
    const std::size_t n = bus::encode(frame, bytes);
    (void)transport_.send(std::span<const std::byte>(bytes.data(), n));
  }

  bus::FrameTransport& transport_;
  JointPlant& plant_;
  Parameters parameters_;
  bus::JointLimits limits_{};
  bus::FrameReceiver<bus::CommandFrame> receiver_;
  bus::CommandFrame command_{};
  std::uint32_t session_ = 0;
  bool ever_heard_ = false;
  std::uint32_t missed_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t last_master_sequence_ = 0;
  std::uint32_t cycle_ = 0;
  std::uint32_t stalled_cycles_ = 0;
  JointFault fault_ = JointFault::none;
  bool reset_level_ = false;
  bool braked_ = false;
  bool damping_ = false;
  std::array<float, bus::kJoints> applied_{};
};

}  // namespace wiper::hal::mock

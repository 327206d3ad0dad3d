#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "hal/bus/frame.hpp"

namespace wiper::hal::bus {

/// Why frames were dropped, one counter per cause, and what the sequence numbers said.
struct ReceiveCounters {
  std::uint32_t accepted = 0;
  std::uint32_t length = 0;
  std::uint32_t magic = 0;
  std::uint32_t version = 0;
  std::uint32_t crc = 0;
  std::uint32_t type = 0;
  std::uint32_t reserved = 0;
  std::uint32_t value = 0;
  std::uint32_t data_id = 0;
  std::uint32_t session = 0;
  std::uint32_t duplicate_or_old = 0;  ///< sequence not newer than the last accepted
  std::uint32_t lost = 0;              ///< frames skipped over by sequence gaps
  std::uint32_t stale = 0;             ///< a state whose sample counter did not advance
  std::uint32_t out_of_range = 0;      ///< a value beyond the configured limits
  std::uint32_t position_jump = 0;     ///< q moved faster than the velocity limit allows
};

/// What receive() made of a frame.
enum class Reception : std::uint8_t {
  accepted,
  none,          ///< no frame arrived
  corrupt,       ///< failed a frame check (length … reserved, value)
  foreign,       ///< another stream (data id) or another session
  old,           ///< a duplicate or an older frame
  stale,         ///< a state with no fresh sample
  out_of_range,  ///< a value beyond its limit
};

/// Wrap-safe sequence arithmetic: a frame is newer iff (int32)(seq − last) > 0; the frames
/// skipped over are counted lost. The first frame of a session is always newer.
class SequenceTracker {
 public:
  /// Whether `sequence` is newer than the last accepted; `skipped` gets the frames between.
  bool newer(std::uint32_t sequence, std::uint32_t& skipped) const {
    skipped = 0;
    if (!has_last_) {
      return true;
    }
    const auto d = static_cast<std::int32_t>(sequence - last_);
    if (d <= 0) {
      return false;
    }
    skipped = static_cast<std::uint32_t>(d - 1);
    return true;
  }
  void accept(std::uint32_t sequence) {
    last_ = sequence;
    has_last_ = true;
  }
  void reset() { has_last_ = false; }
  bool has_last() const { return has_last_; }
  std::uint32_t last() const { return last_; }

 private:
  std::uint32_t last_ = 0;
  bool has_last_ = false;
};

/// Limits a received value must keep, per joint (the receiver's own range check).
struct JointLimits {
  std::array<std::int32_t, kJoints> position_urad{};    ///< |q| at most this
  std::array<std::int32_t, kJoints> velocity_urad_s{};  ///< |q̇| at most this
  std::array<std::int32_t, kJoints> torque_mnm{};       ///< |τ| at most this

  /// The same limits on every joint.
  static JointLimits uniform(std::int32_t position_urad, std::int32_t velocity_urad_s,
                             std::int32_t torque_mnm) {
    JointLimits limits;
    limits.position_urad.fill(position_urad);
    limits.velocity_urad_s.fill(velocity_urad_s);
    limits.torque_mnm.fill(torque_mnm);
    return limits;
  }
};

/// The receiving end of one stream (the master receives states, the arm receives commands):
/// frame checks (length, magic, version, CRC, type, reserved), then data id, then session,
/// then sequence, then staleness, ranges and (for states) a position jump beyond the velocity
/// limit; the first failure drops the frame and counts its cause. Nothing but the counters
/// changes on a drop.
template <typename Frame>
class FrameReceiver {
 public:
  void configure(std::uint16_t data_id, std::uint32_t session_id, const JointLimits& limits) {
    data_id_ = data_id;
    session_id_ = session_id;
    limits_ = limits;
    sequence_.reset();
    has_sample_ = false;
  }

  Reception receive(std::span<const std::byte> bytes, Frame& out) {
    Frame frame;
    const FrameError error = decode(bytes, frame);
    if (error != FrameError::none) {
      count(error);
      return Reception::corrupt;
    }
    if (frame.header.data_id != data_id_) {
      ++counters_.data_id;
      return Reception::foreign;
    }
    if (frame.header.session_id != session_id_) {
      ++counters_.session;
      return Reception::foreign;
    }
    std::uint32_t skipped = 0;
    if (!sequence_.newer(frame.header.sequence, skipped)) {
      ++counters_.duplicate_or_old;
      return Reception::old;
    }
    if (is_stale(frame)) {
      ++counters_.stale;
      sequence_.accept(frame.header.sequence);  // a valid frame that carries no fresh sample
      return Reception::stale;
    }
    if (!in_range(frame)) {
      ++counters_.out_of_range;
      return Reception::out_of_range;
    }
    if (jumped(frame)) {
      ++counters_.position_jump;
      return Reception::out_of_range;
    }
    sequence_.accept(frame.header.sequence);
    counters_.lost += skipped;
    ++counters_.accepted;
    note_sample(frame);
    out = frame;
    return Reception::accepted;
  }

  const ReceiveCounters& counters() const { return counters_; }
  /// The last accepted sequence: the ack_sequence to send back.
  std::uint32_t last_sequence() const { return sequence_.last(); }

 private:
  void count(FrameError error) {
    switch (error) {
      case FrameError::length:
        ++counters_.length;
        break;
      case FrameError::magic:
        ++counters_.magic;
        break;
      case FrameError::version:
        ++counters_.version;
        break;
      case FrameError::crc:
        ++counters_.crc;
        break;
      case FrameError::type:
        ++counters_.type;
        break;
      case FrameError::reserved:
        ++counters_.reserved;
        break;
      case FrameError::value:
      case FrameError::none:
        ++counters_.value;
        break;
    }
  }

  static bool within(std::int32_t value, std::int32_t limit) {
    return value >= -limit && value <= limit;
  }

  bool is_stale(const StateFrame& frame) const {
    return has_sample_ && frame.sample_counter == last_sample_;
  }
  bool is_stale(const CommandFrame&) const { return false; }

  bool in_range(const StateFrame& frame) const {
    for (std::size_t j = 0; j < kJoints; ++j) {
      if (!within(frame.position_urad[j], limits_.position_urad[j]) ||
          !within(frame.velocity_urad_s[j], limits_.velocity_urad_s[j]) ||
          !within(frame.torque_mnm[j], limits_.torque_mnm[j])) {
        return false;
      }
    }
    return true;
  }
  bool in_range(const CommandFrame& frame) const {
    for (std::size_t j = 0; j < kJoints; ++j) {
      if (!within(frame.torque_mnm[j], limits_.torque_mnm[j])) {
        return false;
      }
    }
    return true;
  }

  // A position sample further from the last accepted one than the velocity limit allows over
  // the time between them (with 10 % and 100 µrad of slack): a sensor glitch, not motion.
  bool jumped(const StateFrame& frame) const {
    if (!has_sample_) {
      return false;
    }
    // float: the board's FPU is single precision (positions of a few 10⁶ µrad are exact).
    const float dt_s = static_cast<float>(frame.header.time_us - last_time_us_) * 1e-6f;
    for (std::size_t j = 0; j < kJoints; ++j) {
      const float step =
          static_cast<float>(frame.position_urad[j]) - static_cast<float>(last_position_[j]);
      const float allowed = 1.1f * static_cast<float>(limits_.velocity_urad_s[j]) * dt_s + 100.0f;
      if (step > allowed || -step > allowed) {
        return true;
      }
    }
    return false;
  }
  bool jumped(const CommandFrame&) const { return false; }

  void note_sample(const StateFrame& frame) {
    last_sample_ = frame.sample_counter;
    last_time_us_ = frame.header.time_us;
    last_position_ = frame.position_urad;
    has_sample_ = true;
  }
  void note_sample(const CommandFrame&) {}

  std::uint16_t data_id_ = 0;
  std::uint32_t session_id_ = 0;
  JointLimits limits_{};
  SequenceTracker sequence_;
  std::uint32_t last_sample_ = 0;
  std::uint32_t last_time_us_ = 0;
  std::array<std::int32_t, kJoints> last_position_{};
  bool has_sample_ = false;
  ReceiveCounters counters_{};
};

}  // namespace wiper::hal::bus

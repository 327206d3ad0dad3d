#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace wiper::hal::bus {

/// The joint-torque bus frames, "JTB v1" (docs/bus-protocol.md): fixed length per type,
/// little-endian, integer fixed-point payloads (NaN cannot travel), a CRC-32C trailer. Frames
/// are encoded and decoded field by field, never by copying structs.
constexpr std::size_t kJoints = 7;
constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 24;
constexpr std::size_t kCrcBytes = 4;
constexpr std::size_t kCommandPayloadBytes = 32;
constexpr std::size_t kStatePayloadBytes = 136;
constexpr std::size_t kCommandFrameBytes = kHeaderBytes + kCommandPayloadBytes + kCrcBytes;  // 60
constexpr std::size_t kStateFrameBytes = kHeaderBytes + kStatePayloadBytes + kCrcBytes;      // 164
constexpr std::size_t kMaxFrameBytes = kStateFrameBytes;

enum class MessageType : std::uint8_t { command = 1, state = 2 };

/// What the master asks of the joints.
enum class CommandMode : std::uint8_t {
  torque_off = 0,  ///< no torque (the joints' brakes decide)
  torque = 1,      ///< apply torque_mnm
  hold_damp = 2,   ///< joint-local damping, τ = −D·q̇
  brake = 3,       ///< engage the brakes
};

struct Header {
  MessageType type = MessageType::command;
  std::uint16_t data_id = 0;       ///< the stream: fixed per arm and direction
  std::uint32_t session_id = 0;    ///< chosen by the master at (re)connect, echoed by the arm
  std::uint32_t sequence = 0;      ///< +1 per frame sent, wraps mod 2³²
  std::uint32_t ack_sequence = 0;  ///< the last valid sequence received from the peer
  std::uint32_t time_us = 0;       ///< the sender's monotonic clock, wraps

  bool operator==(const Header&) const = default;
};

struct CommandFrame {
  Header header{};
  CommandMode mode = CommandMode::torque_off;
  bool enable_request = false;
  bool fault_reset = false;  ///< acted on at its rising edge
  std::array<std::int32_t, kJoints> torque_mnm{};

  bool operator==(const CommandFrame&) const = default;
};

struct StateFrame {
  Header header{};
  std::uint8_t drive_state = 0;
  std::uint8_t fault_code = 0;
  std::uint16_t status_flags = 0;
  std::uint32_t sample_counter = 0;  ///< advances with every sensor sample
  std::array<std::int32_t, kJoints> position_urad{};
  std::array<std::int32_t, kJoints> velocity_urad_s{};
  std::array<std::int32_t, kJoints> torque_mnm{};          ///< link-side torque sensors
  std::array<std::int32_t, kJoints> applied_torque_mnm{};  ///< after the joints' own clamps
  std::array<std::int16_t, kJoints> temperature_decidegc{};
  std::uint8_t joint_valid_mask = 0;

  bool operator==(const StateFrame&) const = default;
};

/// Why a frame was refused, in the order the checks run (docs/bus-protocol.md).
enum class FrameError : std::uint8_t {
  none = 0,
  length,    ///< not a command's or a state's length, or payload_len disagrees
  magic,     ///< not 'J', 'T'
  version,   ///< not version 1
  crc,       ///< the trailer does not match
  type,      ///< an unknown type, or not the type expected
  reserved,  ///< a reserved field or bit is not zero
  value,     ///< a field outside its range (an unknown mode)
};

/// A stable name for logs and `wipe frame decode`.
const char* to_string(FrameError error);

/// Writes the frame; returns its length (kCommandFrameBytes / kStateFrameBytes), or 0 if `out`
/// is too small.
std::size_t encode(const CommandFrame& frame, std::span<std::byte> out);
std::size_t encode(const StateFrame& frame, std::span<std::byte> out);

/// The type a frame claims (after the length, magic, version and CRC checks).
FrameError peek_type(std::span<const std::byte> bytes, MessageType& type);

/// Decodes one frame of the given type; the checks run in order and the first failure is
/// returned (nothing is written to `out` then).
FrameError decode(std::span<const std::byte> bytes, CommandFrame& out);
FrameError decode(std::span<const std::byte> bytes, StateFrame& out);

}  // namespace wiper::hal::bus

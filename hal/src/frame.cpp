#include "hal/bus/frame.hpp"

#include "algo/core/enum_names.hpp"
#include "hal/bus/crc32c.hpp"
#include "hal/little_endian.hpp"

namespace wiper::hal::bus {
namespace {

constexpr std::byte kMagic0{0x4A};  // 'J'
constexpr std::byte kMagic1{0x54};  // 'T'

using Writer = LittleEndianWriter;
using Reader = LittleEndianReader;

std::size_t payload_bytes(MessageType type) {
  return type == MessageType::command ? kCommandPayloadBytes : kStatePayloadBytes;
}

void write_header(Writer& w, const Header& h, MessageType type) {
  w.u8(static_cast<std::uint8_t>(kMagic0));
  w.u8(static_cast<std::uint8_t>(kMagic1));
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u16(h.data_id);
  w.u16(static_cast<std::uint16_t>(payload_bytes(type)));
  w.u32(h.session_id);
  w.u32(h.sequence);
  w.u32(h.ack_sequence);
  w.u32(h.time_us);
}

std::size_t finish(std::span<std::byte> out, const Writer& w) {
  Writer trailer(out.subspan(w.at()));
  trailer.u32(crc32c(out.first(w.at())));
  return w.at() + kCrcBytes;
}

// The checks every frame passes before its payload is read: length (known frame length,
// payload_len agreeing), magic, version, CRC, type.
FrameError check(std::span<const std::byte> bytes, MessageType& type) {
  if (bytes.size() != kCommandFrameBytes && bytes.size() != kStateFrameBytes) {
    return FrameError::length;
  }
  Reader r(bytes, 6);
  if (r.u16() != bytes.size() - kHeaderBytes - kCrcBytes) {
    return FrameError::length;
  }
  if (bytes[0] != kMagic0 || bytes[1] != kMagic1) {
    return FrameError::magic;
  }
  if (static_cast<std::uint8_t>(bytes[2]) != kVersion) {
    return FrameError::version;
  }
  const std::size_t body = bytes.size() - kCrcBytes;
  if (Reader(bytes, body).u32() != crc32c(bytes.first(body))) {
    return FrameError::crc;
  }
  const auto claimed = static_cast<std::uint8_t>(bytes[3]);
  if (claimed != static_cast<std::uint8_t>(MessageType::command) &&
      claimed != static_cast<std::uint8_t>(MessageType::state)) {
    return FrameError::type;
  }
  type = static_cast<MessageType>(claimed);
  if (bytes.size() != kHeaderBytes + payload_bytes(type) + kCrcBytes) {
    return FrameError::type;  // a valid frame of one type, claiming the other
  }
  return FrameError::none;
}

Header read_header(Reader& r, MessageType type) {
  Header h;
  h.type = type;
  (void)r.u32();  // magic, version, type: checked
  h.data_id = r.u16();
  (void)r.u16();  // payload_len: checked
  h.session_id = r.u32();
  h.sequence = r.u32();
  h.ack_sequence = r.u32();
  h.time_us = r.u32();
  return h;
}

FrameError decode_expecting(std::span<const std::byte> bytes, MessageType expected) {
  MessageType type = MessageType::command;
  const FrameError error = check(bytes, type);
  if (error != FrameError::none) {
    return error;
  }
  return type == expected ? FrameError::none : FrameError::type;
}

}  // namespace

const char* to_string(FrameError error) {
  static constexpr std::array<const char*, 8> kNames{"none", "length", "magic",    "version",
                                                     "crc",  "type",   "reserved", "value"};
  static_assert(kNames.size() == static_cast<std::size_t>(FrameError::value) + 1);
  return enum_name(error, kNames, "unknown");
}

std::size_t encode(const CommandFrame& frame, std::span<std::byte> out) {
  if (out.size() < kCommandFrameBytes) {
    return 0;
  }
  Writer w(out);
  write_header(w, frame.header, MessageType::command);
  w.u8(static_cast<std::uint8_t>(frame.mode));
  w.u8(static_cast<std::uint8_t>((frame.enable_request ? 1u : 0u) | (frame.fault_reset ? 2u : 0u)));
  w.u16(0);  // reserved
  for (const std::int32_t tau : frame.torque_mnm) {
    w.i32(tau);
  }
  return finish(out, w);
}

std::size_t encode(const StateFrame& frame, std::span<std::byte> out) {
  if (out.size() < kStateFrameBytes) {
    return 0;
  }
  Writer w(out);
  write_header(w, frame.header, MessageType::state);
  w.u8(frame.drive_state);
  w.u8(frame.fault_code);
  w.u16(frame.status_flags);
  w.u32(frame.sample_counter);
  for (const auto* field : {&frame.position_urad, &frame.velocity_urad_s, &frame.torque_mnm,
                            &frame.applied_torque_mnm}) {
    for (const std::int32_t v : *field) {
      w.i32(v);
    }
  }
  for (const std::int16_t t : frame.temperature_decidegc) {
    w.i16(t);
  }
  w.u8(frame.joint_valid_mask);
  w.u8(0);  // reserved
  return finish(out, w);
}

FrameError peek_type(std::span<const std::byte> bytes, MessageType& type) {
  return check(bytes, type);
}

FrameError decode(std::span<const std::byte> bytes, CommandFrame& out) {
  const FrameError error = decode_expecting(bytes, MessageType::command);
  if (error != FrameError::none) {
    return error;
  }
  Reader r(bytes);
  CommandFrame frame;
  frame.header = read_header(r, MessageType::command);
  const std::uint8_t mode = r.u8();
  const std::uint8_t flags = r.u8();
  const std::uint16_t reserved = r.u16();
  if ((flags & ~3u) != 0 || reserved != 0) {
    return FrameError::reserved;
  }
  if (mode > static_cast<std::uint8_t>(CommandMode::brake)) {
    return FrameError::value;
  }
  frame.mode = static_cast<CommandMode>(mode);
  frame.enable_request = (flags & 1u) != 0;
  frame.fault_reset = (flags & 2u) != 0;
  for (std::int32_t& tau : frame.torque_mnm) {
    tau = r.i32();
  }
  out = frame;
  return FrameError::none;
}

FrameError decode(std::span<const std::byte> bytes, StateFrame& out) {
  const FrameError error = decode_expecting(bytes, MessageType::state);
  if (error != FrameError::none) {
    return error;
  }
  Reader r(bytes);
  StateFrame frame;
  frame.header = read_header(r, MessageType::state);
  frame.drive_state = r.u8();
  frame.fault_code = r.u8();
  frame.status_flags = r.u16();
  frame.sample_counter = r.u32();
  for (auto* field : {&frame.position_urad, &frame.velocity_urad_s, &frame.torque_mnm,
                      &frame.applied_torque_mnm}) {
    for (std::int32_t& v : *field) {
      v = r.i32();
    }
  }
  for (std::int16_t& t : frame.temperature_decidegc) {
    t = r.i16();
  }
  frame.joint_valid_mask = r.u8();
  if (r.u8() != 0 || (frame.joint_valid_mask & 0x80u) != 0) {
    return FrameError::reserved;
  }
  out = frame;
  return FrameError::none;
}

}  // namespace wiper::hal::bus

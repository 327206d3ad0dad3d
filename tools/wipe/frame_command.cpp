#include "frame_command.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "hal/bus/frame.hpp"
#include "json_input.hpp"
#include "quote_input.hpp"

namespace wiper::tools {
namespace {

using namespace wiper::hal::bus;

constexpr const char* kModes[] = {"torque_off", "torque", "hold_damp", "brake"};

const char* explain(FrameError error) {
  switch (error) {
    case FrameError::length:
      return "not the length of a command (60 bytes) or a state (164 bytes), or payload_len "
             "disagrees";
    case FrameError::magic:
      return "the magic is not 'JT'";
    case FrameError::version:
      return "not version 1";
    case FrameError::crc:
      return "the CRC-32C trailer does not match";
    case FrameError::type:
      return "an unknown message type, or one that does not fit the length";
    case FrameError::reserved:
      return "a reserved field or flag bit is not zero";
    case FrameError::value:
      return "a field is out of range (an unknown mode)";
    case FrameError::none:
      break;
  }
  return "";
}

nlohmann::json header_json(const Header& h, const char* type) {
  return {{"type", type},           {"data_id", h.data_id},           {"session_id", h.session_id},
          {"sequence", h.sequence}, {"ack_sequence", h.ack_sequence}, {"time_us", h.time_us}};
}

int decode_stdin() {
  const std::vector<char> raw((std::istreambuf_iterator<char>(std::cin)),
                              std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    bytes[i] = static_cast<std::byte>(raw[i]);
  }
  MessageType type = MessageType::command;
  FrameError error = peek_type(bytes, type);
  nlohmann::json out;
  if (error == FrameError::none && type == MessageType::command) {
    CommandFrame f;
    error = decode(bytes, f);
    if (error == FrameError::none) {
      out = header_json(f.header, "cmd");
      out["mode"] = kModes[static_cast<int>(f.mode)];
      out["enable_request"] = f.enable_request;
      out["fault_reset"] = f.fault_reset;
      out["torque_mnm"] = f.torque_mnm;
    }
  } else if (error == FrameError::none) {
    StateFrame f;
    error = decode(bytes, f);
    if (error == FrameError::none) {
      out = header_json(f.header, "state");
      out["drive_state"] = f.drive_state;
      out["fault_code"] = f.fault_code;
      out["status_flags"] = f.status_flags;
      out["sample_counter"] = f.sample_counter;
      out["position_urad"] = f.position_urad;
      out["velocity_urad_s"] = f.velocity_urad_s;
      out["torque_mnm"] = f.torque_mnm;
      out["applied_torque_mnm"] = f.applied_torque_mnm;
      out["temperature_decidegc"] = f.temperature_decidegc;
      out["joint_valid_mask"] = f.joint_valid_mask;
    }
  }
  if (error != FrameError::none) {
    throw InputError(std::string("rejected by the ") + to_string(error) + " check (" +
                     explain(error) + "; " + std::to_string(bytes.size()) + " bytes read)");
  }
  std::cout << out.dump() << '\n';
  return 0;
}

// An integer field within [low, high], or `fallback` when absent.
template <typename T>
T field(const nlohmann::json& json, const char* name, T fallback) {
  if (!json.contains(name)) {
    return fallback;
  }
  const nlohmann::json& value = json[name];
  if (!value.is_number_integer() || value.get<long long>() < std::numeric_limits<T>::min() ||
      value.get<long long>() > static_cast<long long>(std::numeric_limits<T>::max())) {
    throw InputError(std::string("\"") + name + "\" must be an integer from " +
                     std::to_string(static_cast<long long>(std::numeric_limits<T>::min())) +
                     " to " +
                     std::to_string(static_cast<long long>(std::numeric_limits<T>::max())) +
                     ", got " + value.dump());
  }
  return static_cast<T>(value.get<long long>());
}

template <typename T>
void joints(const nlohmann::json& json, const char* name, std::array<T, kJoints>& out) {
  if (!json.contains(name)) {
    return;
  }
  const nlohmann::json& list = json[name];
  if (!list.is_array() || list.size() != kJoints) {
    throw InputError(std::string("\"") + name + "\" must be a list of 7 integers");
  }
  for (std::size_t j = 0; j < kJoints; ++j) {
    out[j] = field<T>(nlohmann::json{{"v", list[j]}}, "v", T{});
  }
}

bool flag(const nlohmann::json& json, const char* name) {
  if (!json.contains(name)) {
    return false;
  }
  if (!json[name].is_boolean()) {
    throw InputError(std::string("\"") + name + "\" must be true or false");
  }
  return json[name].get<bool>();
}

Header header_from(const nlohmann::json& json, MessageType type) {
  Header h;
  h.type = type;
  h.data_id = field<std::uint16_t>(json, "data_id", 0);
  h.session_id = field<std::uint32_t>(json, "session_id", 0);
  h.sequence = field<std::uint32_t>(json, "sequence", 0);
  h.ack_sequence = field<std::uint32_t>(json, "ack_sequence", 0);
  h.time_us = field<std::uint32_t>(json, "time_us", 0);
  return h;
}

int encode_stdout(const CommandLine& options) {
  const std::string type = options.required_text("type");
  if (type != "cmd" && type != "state") {
    throw UsageError("--type must be cmd or state, got '" + type + "'");
  }
  nlohmann::json json = nlohmann::json::object();
  if (const auto path = options.text("json")) {
    json = read_json(*path);
    if (!json.is_object()) {
      throw InputError("'" + *path + "' must hold one JSON object of frame fields");
    }
    if (json.contains("type") && json["type"] != type) {
      throw InputError("'" + *path + "' holds a " +
                       json["type"].dump(-1, ' ', true, nlohmann::json::error_handler_t::replace) +
                       " frame, not " + type);
    }
    static const std::vector<std::string> kHeader = {"type",     "data_id",      "session_id",
                                                     "sequence", "ack_sequence", "time_us"};
    static const std::vector<std::string> kCommand = {"mode", "enable_request", "fault_reset",
                                                      "torque_mnm"};
    static const std::vector<std::string> kState = {
        "drive_state",          "fault_code",      "status_flags", "sample_counter",
        "position_urad",        "velocity_urad_s", "torque_mnm",   "applied_torque_mnm",
        "temperature_decidegc", "joint_valid_mask"};
    const auto& payload = type == "cmd" ? kCommand : kState;
    for (const auto& item : json.items()) {
      const std::string& key = item.key();
      if (std::find(kHeader.begin(), kHeader.end(), key) == kHeader.end() &&
          std::find(payload.begin(), payload.end(), key) == payload.end()) {
        throw InputError("'" + *path + "': no field \"" + key + "\" in a " + type + " frame");
      }
    }
  }
  std::array<std::byte, kMaxFrameBytes> bytes{};
  std::size_t size = 0;
  if (type == "cmd") {
    CommandFrame f;
    f.header = header_from(json, MessageType::command);
    const std::string mode = json.value("mode", std::string("torque_off"));
    bool known = false;
    for (int k = 0; k < 4; ++k) {
      if (mode == kModes[k]) {
        f.mode = static_cast<CommandMode>(k);
        known = true;
      }
    }
    if (!known) {
      throw InputError("\"mode\" must be torque_off, torque, hold_damp or brake, got " +
                       quote_input(mode));
    }
    f.enable_request = flag(json, "enable_request");
    f.fault_reset = flag(json, "fault_reset");
    joints(json, "torque_mnm", f.torque_mnm);
    size = encode(f, bytes);
  } else {
    StateFrame f;
    f.header = header_from(json, MessageType::state);
    f.drive_state = field<std::uint8_t>(json, "drive_state", 0);
    f.fault_code = field<std::uint8_t>(json, "fault_code", 0);
    f.status_flags = field<std::uint16_t>(json, "status_flags", 0);
    f.sample_counter = field<std::uint32_t>(json, "sample_counter", 0);
    joints(json, "position_urad", f.position_urad);
    joints(json, "velocity_urad_s", f.velocity_urad_s);
    joints(json, "torque_mnm", f.torque_mnm);
    joints(json, "applied_torque_mnm", f.applied_torque_mnm);
    joints(json, "temperature_decidegc", f.temperature_decidegc);
    f.joint_valid_mask = field<std::uint8_t>(json, "joint_valid_mask", 0);
    if ((f.joint_valid_mask & 0x80u) != 0) {
      throw InputError("\"joint_valid_mask\" has 7 joint bits; bit 7 is reserved");
    }
    size = encode(f, bytes);
  }
  std::fwrite(bytes.data(), 1, size, stdout);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int run_frame(const std::vector<std::string>& arguments) {
  if (arguments.empty() || (arguments[0] != "decode" && arguments[0] != "encode")) {
    throw UsageError("frame needs decode or encode");
  }
  const std::vector<std::string> rest(arguments.begin() + 1, arguments.end());
  if (arguments[0] == "decode") {
    const CommandLine options(rest, {});
    return decode_stdin();
  }
  return encode_stdout(CommandLine(rest, {"type", "json"}));
}

}  // namespace wiper::tools

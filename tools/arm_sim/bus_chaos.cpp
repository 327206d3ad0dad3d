#include "bus_chaos.hpp"

#include <cstdlib>
#include <sstream>

#include "command_line.hpp"
#include "quote_input.hpp"

namespace wiper::tools {

hal::mock::ChaosOptions parse_chaos(const std::string& text, std::uint32_t seed) {
  hal::mock::ChaosOptions options;
  options.seed = seed;
  if (text == "off") {
    return options;
  }
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const std::size_t equals = item.find('=');
    const std::string name = item.substr(0, equals);
    const std::string value = equals == std::string::npos ? "" : item.substr(equals + 1);
    char* end = nullptr;
    const long number = std::strtol(value.c_str(), &end, 10);
    const bool count = name == "burst_length" || name == "delay_frames" || name == "flip_bits";
    const long high = count ? 100 : 1000;
    if (value.empty() || *end != '\0' || number < (count ? 1 : 0) || number > high) {
      throw InputError("chaos " + quote_input(item) + ": NAME=VALUE with VALUE " +
                       (count ? "1 to 100" : "0 to 1000 per mille"));
    }
    const auto v = static_cast<std::uint16_t>(number);
    if (name == "drop") {
      options.drop_per_mille = v;
    } else if (name == "burst") {
      options.burst_per_mille = v;
    } else if (name == "burst_length") {
      options.burst_length = v;
    } else if (name == "duplicate") {
      options.duplicate_per_mille = v;
    } else if (name == "reorder") {
      options.reorder_per_mille = v;
    } else if (name == "delay") {
      options.delay_per_mille = v;
    } else if (name == "delay_frames") {
      options.delay_frames = v;
    } else if (name == "flip") {
      options.flip_per_mille = v;
    } else if (name == "flip_bits") {
      options.flip_bits = v;
    } else if (name == "truncate") {
      options.truncate_per_mille = v;
    } else {
      throw InputError("chaos " + quote_input(name) +
                       ": one of drop, burst, burst_length, duplicate, reorder, delay, "
                       "delay_frames, flip, flip_bits, truncate");
    }
  }
  return options;
}

nlohmann::json chaos_counters_json(const hal::mock::ChaosCounters& c) {
  return {{"sent", c.sent},           {"dropped", c.dropped},  {"duplicated", c.duplicated},
          {"reordered", c.reordered}, {"delayed", c.delayed},  {"flipped", c.flipped},
          {"truncated", c.truncated}, {"replayed", c.replayed}};
}

}  // namespace wiper::tools

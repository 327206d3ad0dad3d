#include "quote_input.hpp"

#include "hal/console_stream.hpp"

namespace wiper::tools {

std::string escape_input(std::string_view text) {
  std::string out;
  for (const char c : text) {
    char escaped[4];
    out.append(escaped, static_cast<std::size_t>(hal::escape_byte(c, escaped)));
  }
  return out;
}

std::string quote_input(std::string_view text) {
  return "'" + escape_input(text) + "'";
}

}  // namespace wiper::tools

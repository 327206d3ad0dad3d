#pragma once

#include <string>
#include <string_view>

namespace wiper::tools {

/// Outside text as an error message shows it, escaped as the board's messages are
/// (hal::Escaped: \n, \r, \t, \\ and \xNN for any byte outside ' '…'~'), so that the message
/// stays one line of printable characters whatever the input held.
std::string escape_input(std::string_view text);

/// escape_input() in single quotes: how a message quotes a field, a word, a name.
std::string quote_input(std::string_view text);

}  // namespace wiper::tools

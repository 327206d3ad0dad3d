#pragma once

#include <string>

namespace wiper::tools {

/// Writes `text` and a newline to `path` through a temporary file renamed into place, so a
/// failed or interrupted run leaves no partial output. Throws InputError.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace wiper::tools

#pragma once

#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe frame decode` (one raw JTB frame on stdin → its fields as JSON on stdout) and
/// `wipe frame encode --type cmd|state [--json FILE]` (fields → one raw frame on stdout).
int run_frame(const std::vector<std::string>& arguments);

}  // namespace wiper::tools

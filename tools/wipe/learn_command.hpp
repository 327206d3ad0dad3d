#pragma once

#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe learn --demo DEMO.csv [--kernels N] [--out primitive.json]`: extracts one period from
/// a demonstration, fits the kernel model to it and writes the primitive as JSON. Prints a
/// one-line JSON summary. Throws UsageError or InputError; no file is written on error.
int run_learn(const std::vector<std::string>& arguments);

}  // namespace wiper::tools

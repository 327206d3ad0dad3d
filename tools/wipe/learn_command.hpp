#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe learn --demo DEMO.csv [--kernels N] [--out primitive.json]`: extracts one period from
/// a demonstration, fits the kernel model to it and writes the primitive as JSON. Prints a
/// one-line JSON summary. Throws UsageError or InputError; no file is written on error.
int run_learn(const std::vector<std::string>& arguments);

/// Learns a primitive from samples (t, x, y) of a demonstration: what `wipe learn` writes.
/// Throws InputError (with `source` in the message) when no period or no fit is found.
nlohmann::json learn_primitive(const std::vector<double>& t, const std::vector<double>& x,
                               const std::vector<double>& y, std::size_t kernels,
                               const std::string& source);

/// The one-line summary `wipe learn` prints for a primitive written to `out`.
nlohmann::json learn_summary(const nlohmann::json& primitive, const std::string& out);

}  // namespace wiper::tools

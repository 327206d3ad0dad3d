#pragma once

#include <istream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "algo/geometry/convex_hull.hpp"

namespace wiper::tools {

/// Parses the JSON file at `path`. Throws InputError naming the file.
nlohmann::json read_json(const std::string& path);
/// The same from a stream; `name` stands for the file in messages.
nlohmann::json read_json(std::istream& in, const std::string& name);

/// `[[x, y], …]` as points; throws InputError naming `what` for anything else (non-numbers,
/// pairs of the wrong size). Finite values are not checked here: the algorithms do that.
std::vector<Point2<float>> points_from_json(const nlohmann::json& value, const std::string& what);

}  // namespace wiper::tools

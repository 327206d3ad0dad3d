#include "json_input.hpp"

#include <fstream>

#include "command_line.hpp"
#include "quote_input.hpp"

namespace wiper::tools {

nlohmann::json read_json(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw InputError("cannot read '" + path + "'");
  }
  return read_json(file, path);
}

nlohmann::json read_json(std::istream& in, const std::string& name) {
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {  // a syntax error, a number overflow (406)
    throw InputError("'" + name + "' is not JSON: " + escape_input(error.what()));
  }
}

std::vector<Point2<float>> points_from_json(const nlohmann::json& value, const std::string& what) {
  if (!value.is_array()) {
    throw InputError(what + " must be a list of [x, y] points");
  }
  std::vector<Point2<float>> points;
  for (const nlohmann::json& point : value) {
    if (!point.is_array() || point.size() != 2 || !point[0].is_number() || !point[1].is_number()) {
      // ASCII only (\u escapes), invalid UTF-8 replaced: the message stays printable.
      throw InputError(what + " must be a list of [x, y] points, got " +
                       point.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace));
    }
    points.emplace_back(point[0].get<float>(), point[1].get<float>());
  }
  return points;
}

}  // namespace wiper::tools

#include "command_line.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace wiper::tools {

CommandLine::CommandLine(const std::vector<std::string>& arguments,
                         const std::set<std::string>& known, const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    if (argument.rfind("--", 0) != 0) {
      throw UsageError("unexpected argument '" + argument + "'");
    }
    const std::string name = argument.substr(2);
    if (known.count(name) == 0 && flags.count(name) == 0) {
      throw UsageError("unknown option '" + argument + "'");
    }
    if (values_.count(name) != 0) {
      throw UsageError("option '" + argument + "' given twice");
    }
    if (flags.count(name) != 0) {
      values_[name] = "";
      continue;
    }
    if (i + 1 >= arguments.size()) {
      throw UsageError("option '" + argument + "' needs a value");
    }
    values_[name] = arguments[++i];
  }
}

std::optional<std::string> CommandLine::text(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end()) {
    return std::nullopt;
  }
  return found->second;
}

std::string CommandLine::required_text(const std::string& name) const {
  const auto value = text(name);
  if (!value) {
    throw UsageError("missing --" + name);
  }
  return *value;
}

long CommandLine::integer(const std::string& name, long fallback, long low, long high) const {
  const auto value = text(name);
  if (!value) {
    return fallback;
  }
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(value->c_str(), &end, 10);
  if (errno != 0 || end == value->c_str() || *end != '\0' || parsed < low || parsed > high) {
    throw UsageError("--" + name + " must be an integer from " + std::to_string(low) + " to " +
                     std::to_string(high) + ", got '" + *value + "'");
  }
  return parsed;
}

double CommandLine::number(const std::string& name, double fallback, double low,
                           double high) const {
  const auto value = text(name);
  if (!value) {
    return fallback;
  }
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(value->c_str(), &end);
  if (errno != 0 || end == value->c_str() || *end != '\0' || !std::isfinite(parsed) ||
      parsed < low || parsed > high) {
    std::ostringstream range;
    range << low << " to " << high;
    throw UsageError("--" + name + " must be a number from " + range.str() + ", got '" + *value +
                     "'");
  }
  return parsed;
}

}  // namespace wiper::tools

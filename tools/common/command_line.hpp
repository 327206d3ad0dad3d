#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace wiper::tools {

/// A usage mistake (unknown option, missing value): exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Bad input data or a failed step: exit status 1.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// `--name value` options (and `--flag`s) of one subcommand.
class CommandLine {
 public:
  /// Parses `arguments`; every option must be in `known` (followed by its value) or in `flags`
  /// (alone: has() tells). Throws UsageError.
  CommandLine(const std::vector<std::string>& arguments, const std::set<std::string>& known,
              const std::set<std::string>& flags = {});

  std::optional<std::string> text(const std::string& name) const;
  std::string required_text(const std::string& name) const;
  /// An integer option within [low, high]; `fallback` when absent. Throws UsageError.
  long integer(const std::string& name, long fallback, long low, long high) const;
  /// A finite number within [low, high]; `fallback` when absent. Throws UsageError.
  double number(const std::string& name, double fallback, double low, double high) const;
  /// Whether the option was given.
  bool has(const std::string& name) const { return values_.count(name) != 0; }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace wiper::tools

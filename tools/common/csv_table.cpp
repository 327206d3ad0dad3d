#include "csv_table.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "command_line.hpp"
#include "quote_input.hpp"

namespace wiper::tools {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) {
    const auto first = field.find_first_not_of(" \t\r");
    const auto last = field.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') {
    fields.emplace_back();
  }
  return fields;
}

}  // namespace

namespace {

std::ifstream open_for_reading(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw InputError("cannot read '" + path + "'");
  }
  return file;
}

}  // namespace

CsvTable::CsvTable(const std::string& path) : path_(path) {
  std::ifstream file = open_for_reading(path);
  *this = CsvTable(file, path);
}

CsvTable::CsvTable(std::istream& file, const std::string& path) : path_(path) {
  std::string line;
  if (!std::getline(file, line)) {
    throw InputError("'" + path + "' is empty: expected a header row");
  }
  names_ = split(line);
  columns_.resize(names_.size());
  std::size_t line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;  // blank line
    }
    const std::vector<std::string> fields = split(line);
    if (fields.size() != names_.size()) {
      throw InputError(path + ":" + std::to_string(line_number) + ": " +
                       std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(names_.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(fields[i].c_str(), &end);
      // Whole: strtod stops at a NUL byte inside the field, which is not a number's end.
      if (fields[i].empty() || errno == ERANGE || end != fields[i].c_str() + fields[i].size()) {
        throw InputError(path + ":" + std::to_string(line_number) + ": " + quote_input(fields[i]) +
                         " in column " + quote_input(names_[i]) + " is not a number");
      }
      columns_[i].push_back(value);
    }
    ++rows_;
  }
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) {
      return columns_[i];
    }
  }
  throw InputError("'" + path_ + "' has no column " + quote_input(name));
}

}  // namespace wiper::tools

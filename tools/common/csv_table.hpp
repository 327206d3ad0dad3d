#pragma once

#include <istream>
#include <string>
#include <vector>

namespace wiper::tools {

/// A numeric CSV file with a header row naming its columns.
class CsvTable {
 public:
  /// Reads `path`. Throws InputError for a missing file, an empty file, a row with the wrong
  /// number of fields or a field that is not a number (the message names file and line).
  explicit CsvTable(const std::string& path);
  /// The same from a stream; `name` stands for the file in messages.
  CsvTable(std::istream& in, const std::string& name);

  /// The column named `name`. Throws InputError if there is none.
  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return rows_; }

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

}  // namespace wiper::tools

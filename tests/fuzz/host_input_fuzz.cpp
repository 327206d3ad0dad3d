// The host tools' readers (`wipe learn --demo D.csv`, `wipe plan --region R.json`, plan.json
// and primitive.json) on arbitrary text: they throw InputError (a one-line message of printable
// characters) or nothing,
// never anything else, and what CsvTable accepts is what an independent split and strtod of
// the same text give; points_from_json accepts exactly lists of number pairs.
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "csv_table.hpp"
#include "fuzz_check.hpp"
#include "json_input.hpp"

namespace tools = wiper::tools;

namespace {

// A message for a person: not empty, one line of printable characters (outside text in it is
// quoted escaped), whatever the input held.
bool one_printable_line(const char* message) {
  if (message[0] == '\0') {
    return false;
  }
  for (const char* c = message; *c != '\0'; ++c) {
    if (static_cast<unsigned char>(*c) < 0x20u || static_cast<unsigned char>(*c) > 0x7Eu) {
      return false;
    }
  }
  return true;
}

std::string trimmed(const std::string& field) {  // as CsvTable trims: spaces, tabs, CR
  const auto first = field.find_first_not_of(" \t\r");
  const auto last = field.find_last_not_of(" \t\r");
  return first == std::string::npos ? "" : field.substr(first, last - first + 1);
}

// The reference: lines at '\n' (a last line without one counts, an empty last does not).
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// Fields at ',', trimmed; a trailing comma makes an empty last field, an empty line none.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  if (line.empty()) {
    return fields;
  }
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    fields.push_back(
        trimmed(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) {
      return fields;
    }
    from = comma + 1;
  }
}

// The reference's verdict on one field: the whole of it a number strtod reads in range.
bool number(const std::string& field, double& value) {
  if (field.empty()) {
    return false;
  }
  char* stop = nullptr;
  errno = 0;
  value = std::strtod(field.c_str(), &stop);
  return errno != ERANGE && stop == field.c_str() + field.size();
}

void csv(const std::string& text) {
  // The reference: accepted, and the columns it gives, or refused.
  const std::vector<std::string> lines = lines_of(text);
  bool accept = !lines.empty();
  const std::vector<std::string> names = accept ? fields_of(lines[0]) : std::vector<std::string>{};
  std::vector<std::vector<double>> columns(names.size());
  for (std::size_t r = 1; accept && r < lines.size(); ++r) {
    if (lines[r].find_first_not_of(" \t\r") == std::string::npos) {
      continue;  // blank
    }
    const std::vector<std::string> fields = fields_of(lines[r]);
    accept = fields.size() == names.size();
    for (std::size_t c = 0; accept && c < names.size(); ++c) {
      double value = 0.0;
      accept = number(fields[c], value);
      columns[c].push_back(value);
    }
  }
  std::istringstream in(text);
  try {
    const tools::CsvTable table(in, "fuzz.csv");
    FUZZ_CHECK(accept);
    for (std::size_t c = 0; c < names.size(); ++c) {
      std::size_t first = 0;  // a repeated name gives the first column of that name
      while (names[first] != names[c]) {
        ++first;
      }
      const std::vector<double>& got = table.column(names[c]);
      FUZZ_CHECK(got.size() == table.rows() && got.size() == columns[first].size());
      for (std::size_t k = 0; k < got.size(); ++k) {
        FUZZ_CHECK(got[k] == columns[first][k] ||
                   (std::isnan(got[k]) && std::isnan(columns[first][k])));
      }
    }
  } catch (const tools::InputError& error) {
    FUZZ_CHECK(!accept);
    FUZZ_CHECK(one_printable_line(error.what()));
  }
}

void json(const std::string& text) {
  std::istringstream in(text);
  try {
    const nlohmann::json value = tools::read_json(in, "fuzz.json");
    for (const char* key : {"outline", "keep_out", "copies", "hull"}) {
      if (value.is_object() && value.contains(key)) {
        try {
          const auto points = tools::points_from_json(value[key], key);
          FUZZ_CHECK(value[key].is_array() && points.size() == value[key].size());
        } catch (const tools::InputError& error) {
          FUZZ_CHECK(one_printable_line(error.what()));
        }
      }
    }
    try {
      const auto points = tools::points_from_json(value, "the document");
      for (std::size_t k = 0; k < points.size(); ++k) {
        FUZZ_CHECK(value[k].size() == 2 && value[k][0].is_number() && value[k][1].is_number());
      }
    } catch (const tools::InputError& error) {
      FUZZ_CHECK(one_printable_line(error.what()));
    }
  } catch (const tools::InputError& error) {
    FUZZ_CHECK(one_printable_line(error.what()));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > 65536) {
    return 0;
  }
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) {
    json(text);
  } else {
    csv(text);
  }
  return 0;
}

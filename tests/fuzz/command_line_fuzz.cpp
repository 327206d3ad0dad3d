// The command port (docs/commands.md) from arbitrary bytes, in chunks the first byte sizes:
// CommandReader gives exactly the lines a reference split gives (lines end at '\n', '\r' is
// dropped, words are split at spaces, a blank line is skipped, a line over kMaxLineBytes or
// with more than kMaxArguments arguments is over_capacity), and every word through the
// argument parsers agrees with the C library's reading of the same text.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "console_command.hpp"
#include "fuzz_check.hpp"

namespace firmware = wiper::firmware;
using wiper::Status;

namespace {

// Hands the input out `chunk` bytes a read (a UART driver's ring drained in pieces).
class InputPort final : public wiper::hal::ByteTransport {
 public:
  InputPort(std::span<const std::byte> bytes, std::size_t chunk) : bytes_(bytes), chunk_(chunk) {}

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override { return bytes.size(); }
  std::size_t do_read(std::span<std::byte> buffer) override {
    const std::size_t given = std::min({buffer.size(), chunk_, bytes_.size() - at_});
    std::copy_n(bytes_.begin() + static_cast<std::ptrdiff_t>(at_), given, buffer.begin());
    at_ += given;
    return given;
  }
  std::span<const std::byte> bytes_;
  std::size_t chunk_;
  std::size_t at_ = 0;
};

struct Expected {
  Status status;
  std::vector<std::string> words;
};

// The reference: what each '\n'-terminated line should give.
std::vector<Expected> split(std::string_view text) {
  std::vector<Expected> out;
  std::size_t start = 0;
  for (std::size_t end = text.find('\n'); end != std::string_view::npos;
       start = end + 1, end = text.find('\n', start)) {
    std::string line;
    for (const char c : text.substr(start, end - start)) {
      if (c != '\r') {
        line += c;
      }
    }
    if (line.size() > firmware::CommandReader::kMaxLineBytes) {
      out.push_back({Status::over_capacity, {}});
      continue;
    }
    std::vector<std::string> words;
    std::size_t at = 0;
    while (at < line.size()) {
      const std::size_t word = line.find_first_not_of(' ', at);
      if (word == std::string::npos) {
        break;
      }
      const std::size_t stop = std::min(line.find(' ', word), line.size());
      words.push_back(line.substr(word, stop - word));
      at = stop;
    }
    if (words.empty()) {
      continue;
    }
    if (words.size() - 1 > firmware::ConsoleCommand::kMaxArguments) {
      out.push_back({Status::over_capacity, {}});
      continue;
    }
    out.push_back({Status::ok, words});
  }
  return out;
}

// [sign] digits [. digits] [e [sign] digits] with at least one digit before the exponent;
// `exponent` gets the exponent's magnitude (saturating at 10^6).
bool decimal_grammar(std::string_view s, long& exponent) {
  std::size_t i = 0;
  std::size_t digits = 0;
  std::size_t exponent_digits = 0;
  exponent = 0;
  auto digit = [&](std::size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
  if (i < s.size() && (s[i] == '+' || s[i] == '-'))
    ++i;
  for (; digit(i); ++i)
    ++digits;
  if (i < s.size() && s[i] == '.') {
    for (++i; digit(i); ++i)
      ++digits;
  }
  if (digits == 0)
    return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-'))
      ++i;
    for (; digit(i); ++i) {
      ++exponent_digits;
      exponent = std::min(exponent * 10 + (s[i] - '0'), 1000000L);
    }
    if (exponent_digits == 0)
      return false;
  }
  return i == s.size();
}

void check_number(std::string_view word) {
  float parsed = 12345.0f;
  const Status status = firmware::parse_number(word, parsed);
  long exponent = 0;
  const bool grammar = decimal_grammar(word, exponent);
  const std::string text(word);
  const double reference = grammar ? std::strtod(text.c_str(), nullptr) : 0.0;
  const bool representable =
      grammar && std::isfinite(reference) && std::fabs(reference) <= static_cast<double>(FLT_MAX);
  if (status != Status::ok) {
    FUZZ_CHECK(parsed == 12345.0f);  // untouched on a refusal
    // (A value at a float's largest may round either way.)
    FUZZ_CHECK(!representable || std::fabs(reference) > 0.999999 * static_cast<double>(FLT_MAX));
    return;
  }
  FUZZ_CHECK(grammar && std::isfinite(parsed));
  const double expected = static_cast<double>(static_cast<float>(reference));
  FUZZ_CHECK(std::fabs(static_cast<double>(parsed) - expected) <=
             1e-6 * std::fabs(expected) + 1e-37);
}

void check_unsigned(std::string_view word) {
  std::uint32_t parsed = 777;
  const Status status = firmware::parse_unsigned(word, parsed);
  const bool digits = !word.empty() && std::all_of(word.begin(), word.end(),
                                                   [](char c) { return c >= '0' && c <= '9'; });
  const std::string text(word);
  const bool fits =
      digits && word.size() <= 10 && std::strtoull(text.c_str(), nullptr, 10) <= 0xFFFFFFFFull;
  FUZZ_CHECK((status == Status::ok) == fits);
  FUZZ_CHECK(status == Status::ok ? parsed == std::strtoull(text.c_str(), nullptr, 10)
                                  : parsed == 777);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::size_t chunk = 1 + data[0] % 64;
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data) + 1, size - 1);
  const std::vector<Expected> expected =
      split(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  InputPort port(bytes, chunk);
  firmware::CommandReader reader(port);
  std::size_t line = 0;
  for (;;) {
    firmware::ConsoleCommand command;
    const Status status = reader.poll(command);
    if (status == Status::empty_input) {
      break;
    }
    FUZZ_CHECK(line < expected.size());
    FUZZ_CHECK(status == expected[line].status);
    if (status == Status::ok) {
      const std::vector<std::string>& words = expected[line].words;
      FUZZ_CHECK(command.verb == words[0] && command.count == words.size() - 1);
      for (std::size_t k = 0; k < command.count; ++k) {
        FUZZ_CHECK(command.arguments[k] == words[k + 1]);
        check_number(command.arguments[k]);
        check_unsigned(command.arguments[k]);
        wiper::Point2<float> point(1.0f, 2.0f);
        if (firmware::parse_point(command.arguments[k], point) == Status::ok) {
          FUZZ_CHECK(std::isfinite(point.x()) && std::isfinite(point.y()));
        }
      }
    }
    ++line;
  }
  FUZZ_CHECK(line == expected.size());
  FUZZ_CHECK(!reader.has_pending());
  return 0;
}

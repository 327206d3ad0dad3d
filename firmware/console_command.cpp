#include "console_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace wiper::firmware {
namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// A decimal number: [sign] digits [. digits] [e [sign] digits]. Parsed by hand (strtof is not
// in the heap-free runtime) in double: the first 19 significant digits make the mantissa (a
// float needs 9), the rest only move the decimal point, and the power of ten is applied in
// steps of at most 10^±300, so that no digit count or exponent overflows on its own ("0e444"
// is 0, "0.<270 zeros>1e300" is 1e29, 400 digits then e-400 is about 1): only the value itself
// may be beyond a float's range.
Status parse_decimal(std::string_view text, double& out) {
  constexpr int kMantissaDigits = 19;
  constexpr long kExponentCap = 100000;  // beyond any double's range from any mantissa here
  std::size_t i = 0;
  double sign = 1.0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    sign = text[i] == '-' ? -1.0 : 1.0;
    ++i;
  }
  double mantissa = 0.0;
  long power = 0;  // of ten, applied to the mantissa
  int significant = 0;
  std::size_t digits = 0;
  auto take = [&](char c, bool fraction) {
    if (significant < kMantissaDigits) {
      mantissa = mantissa * 10.0 + (c - '0');
      significant += mantissa != 0.0 ? 1 : 0;
      power -= fraction ? 1 : 0;
    } else if (!fraction) {
      ++power;  // an integer digit beyond the mantissa's
    }
  };
  for (; i < text.size() && is_digit(text[i]); ++i, ++digits) {
    take(text[i], false);
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && is_digit(text[i]); ++i, ++digits) {
      take(text[i], true);
    }
  }
  if (digits == 0) {
    return Status::malformed_input;
  }
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    long exponent_sign = 1;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
      exponent_sign = text[i] == '-' ? -1 : 1;
      ++i;
    }
    long exponent = 0;
    std::size_t exponent_digits = 0;
    for (; i < text.size() && is_digit(text[i]); ++i, ++exponent_digits) {
      exponent = std::min(exponent * 10 + (text[i] - '0'), kExponentCap);
    }
    if (exponent_digits == 0) {
      return Status::malformed_input;
    }
    power += exponent_sign * exponent;
  }
  if (i != text.size()) {
    return Status::malformed_input;
  }
  double value = mantissa;
  while (power != 0 && value != 0.0 && std::isfinite(value)) {
    const long step = power > 300 ? 300 : (power < -300 ? -300 : power);
    value *= std::pow(10.0, static_cast<double>(step));
    power -= step;
  }
  out = sign * value;
  return Status::ok;
}

}  // namespace

Status CommandReader::poll(ConsoleCommand& out) {
  for (;;) {
    // One byte at a time from the chunk, so that the bytes after a line stay for the next call.
    if (pending_ == consumed_) {
      pending_ = port_.read(chunk_);
      consumed_ = 0;
      if (pending_ == 0) {
        return Status::empty_input;
      }
    }
    const char c = static_cast<char>(chunk_[consumed_++]);
    if (c == '\r') {
      continue;
    }
    if (c != '\n') {
      if (length_ < line_.size()) {
        line_[length_++] = c;
      } else {
        overflowed_ = true;
      }
      continue;
    }
    const bool overflowed = overflowed_;
    const std::size_t length = length_;
    length_ = 0;
    overflowed_ = false;
    if (overflowed) {
      return Status::over_capacity;
    }
    ConsoleCommand command;
    std::size_t at = 0;
    bool first = true;
    while (at < length) {
      while (at < length && line_[at] == ' ') {
        ++at;
      }
      const std::size_t start = at;
      while (at < length && line_[at] != ' ') {
        ++at;
      }
      if (at == start) {
        break;
      }
      const std::string_view word(line_.data() + start, at - start);
      if (first) {
        command.verb = word;
        first = false;
      } else if (command.count < ConsoleCommand::kMaxArguments) {
        command.arguments[command.count++] = word;
      } else {
        return Status::over_capacity;
      }
    }
    if (first) {
      continue;  // a blank line
    }
    out = command;
    return Status::ok;
  }
}

Status parse_number(std::string_view text, float& out) {
  double value = 0.0;
  WIPER_TRY(parse_decimal(text, value));
  if (!std::isfinite(value) ||
      std::fabs(value) > static_cast<double>(std::numeric_limits<float>::max())) {
    return Status::non_finite_input;
  }
  out = static_cast<float>(value);
  return Status::ok;
}

Status parse_unsigned(std::string_view text, std::uint32_t& out) {
  if (text.empty() || text.size() > 10) {
    return text.empty() ? Status::malformed_input : Status::out_of_range;
  }
  std::uint64_t value = 0;
  for (const char c : text) {
    if (!is_digit(c)) {
      return Status::malformed_input;
    }
    value = value * 10u + static_cast<std::uint64_t>(c - '0');
  }
  if (value > std::numeric_limits<std::uint32_t>::max()) {
    return Status::out_of_range;
  }
  out = static_cast<std::uint32_t>(value);
  return Status::ok;
}

Status parse_point(std::string_view text, Point2<float>& out) {
  const std::size_t comma = text.find(',');
  if (comma == std::string_view::npos) {
    return Status::malformed_input;
  }
  float x = 0.0f;
  float y = 0.0f;
  WIPER_TRY(parse_number(text.substr(0, comma), x));
  WIPER_TRY(parse_number(text.substr(comma + 1), y));
  out = Point2<float>(x, y);
  return Status::ok;
}

Status parse_vector3(std::string_view text, Eigen::Vector3f& out) {
  const std::size_t first = text.find(',');
  const std::size_t second = first == std::string_view::npos ? first : text.find(',', first + 1);
  if (second == std::string_view::npos) {
    return Status::malformed_input;
  }
  Point2<float> xy;
  WIPER_TRY(parse_point(text.substr(0, second), xy));
  float z = 0.0f;
  WIPER_TRY(parse_number(text.substr(second + 1), z));
  out = Eigen::Vector3f(xy.x(), xy.y(), z);
  return Status::ok;
}

void PortConsole::do_write(const char* text, std::size_t length) {
  const auto* bytes = reinterpret_cast<const std::byte*>(text);
  const std::size_t written = port_.write(std::span<const std::byte>(bytes, length));
  dropped_ += static_cast<std::uint32_t>(length - written);
}

}  // namespace wiper::firmware

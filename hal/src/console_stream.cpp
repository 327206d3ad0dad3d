#include "hal/console_stream.hpp"

#include <cmath>

namespace wiper::hal {

int format_unsigned(std::uint64_t value, char* buffer) {
  char reversed[20];
  int count = 0;
  do {
    reversed[count++] = static_cast<char>('0' + value % 10u);
    value /= 10u;
  } while (value != 0u);
  for (int i = 0; i < count; ++i) {
    buffer[i] = reversed[count - 1 - i];
  }
  return count;
}

ConsoleStream& ConsoleStream::operator<<(std::string_view text) {
  console_.write(text);
  return *this;
}

ConsoleStream& ConsoleStream::operator<<(unsigned long long value) {
  char digits[20];
  const int count = format_unsigned(value, digits);
  return *this << std::string_view(digits, static_cast<std::size_t>(count));
}

ConsoleStream& ConsoleStream::operator<<(long long value) {
  if (value < 0) {
    // Negate in unsigned arithmetic: -INT64_MIN does not fit an int64.
    *this << '-';
    return *this << (0ull - static_cast<unsigned long long>(value));
  }
  return *this << static_cast<unsigned long long>(value);
}

int escape_byte(char c, char out[4]) {
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x20u && byte <= 0x7Eu && c != '\\') {
    out[0] = c;
    return 1;
  }
  out[0] = '\\';
  switch (c) {
    case '\\':
      out[1] = '\\';
      return 2;
    case '\n':
      out[1] = 'n';
      return 2;
    case '\r':
      out[1] = 'r';
      return 2;
    case '\t':
      out[1] = 't';
      return 2;
    default:
      break;
  }
  constexpr const char* kDigits = "0123456789abcdef";
  out[1] = 'x';
  out[2] = kDigits[byte >> 4u];
  out[3] = kDigits[byte & 0xFu];
  return 4;
}

ConsoleStream& ConsoleStream::operator<<(Escaped escaped) {
  for (const char c : escaped.text) {
    char out[4];
    const int length = escape_byte(c, out);
    *this << std::string_view(out, static_cast<std::size_t>(length));
  }
  return *this;
}

ConsoleStream& ConsoleStream::operator<<(Hex hex) {
  static constexpr char kDigits[] = "0123456789abcdef";
  const int digits = hex.digits < 1 ? 1 : (hex.digits > 8 ? 8 : hex.digits);
  char text[10] = {'0', 'x'};
  for (int i = 0; i < digits; ++i) {
    const int shift = 4 * (digits - 1 - i);
    text[2 + i] = kDigits[(hex.value >> shift) & 0xFu];
  }
  return *this << std::string_view(text, static_cast<std::size_t>(2 + digits));
}

ConsoleStream& ConsoleStream::operator<<(Decimal decimal) {
  double value = decimal.value;
  if (value != value) {
    return *this << "nan";
  }
  if (value < 0.0) {
    *this << '-';
    value = -value;
  }
  if (value > 1.7976931348623157e308) {
    return *this << "inf";
  }
  if (value == 0.0) {
    return *this << '0';
  }
  const int significant =
      decimal.significant < 1 ? 1 : (decimal.significant > 9 ? 9 : decimal.significant);

  // Normalise to [1, 10) and round to `significant` digits. Diagnostics only: the repeated
  // scaling may cost the last digit for extreme exponents.
  int exponent = 0;
  while (value >= 10.0) {
    value /= 10.0;
    ++exponent;
  }
  while (value < 1.0) {
    value *= 10.0;
    --exponent;
  }
  std::uint64_t scale = 1;
  for (int i = 1; i < significant; ++i) {
    scale *= 10u;
  }
  auto mantissa = static_cast<std::uint64_t>(std::llround(value * static_cast<double>(scale)));
  if (mantissa >= scale * 10u) {
    mantissa /= 10u;
    ++exponent;
  }
  char digits[20];
  int count = format_unsigned(mantissa, digits);
  while (count > 1 && digits[count - 1] == '0') {
    --count;  // trailing zeros carry no information
  }
  const std::string_view all(digits, static_cast<std::size_t>(count));

  if (exponent >= -4 && exponent < 9) {
    if (exponent < 0) {
      *this << "0.";
      for (int i = -1; i > exponent; --i) {
        *this << '0';
      }
      return *this << all;
    }
    const std::size_t integer_digits = static_cast<std::size_t>(exponent) + 1;
    if (all.size() <= integer_digits) {
      *this << all;
      for (std::size_t i = all.size(); i < integer_digits; ++i) {
        *this << '0';
      }
      return *this;
    }
    return *this << all.substr(0, integer_digits) << '.' << all.substr(integer_digits);
  }
  *this << all.substr(0, 1);
  if (all.size() > 1) {
    *this << '.' << all.substr(1);
  }
  return *this << 'e' << (exponent < 0 ? "-" : "+") << (exponent < 0 ? -exponent : exponent);
}

}  // namespace wiper::hal

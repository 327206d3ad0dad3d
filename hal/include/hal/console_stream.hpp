#pragma once

#include <cstdint>
#include <string_view>

#include "hal/console.hpp"

namespace wiper::hal {

/// An unsigned value printed as 0x-prefixed hexadecimal with `digits` digits.
struct Hex {
  std::uint32_t value;
  int digits = 8;
};

/// Outside text quoted in a message, escaped so that the message stays one line of printable
/// characters: a backslash, \n, \r, \t and \xNN for any other byte outside ' '…'~'.
struct Escaped {
  std::string_view text;
};

/// One byte as Escaped prints it, into `out`; returns how many characters (1 to 4).
int escape_byte(char c, char out[4]);

/// A floating-point value printed with `significant` significant digits (1..9): fixed notation
/// for 1e-4 <= |x| < 1e9, scientific otherwise; "nan", "inf", "-inf" for non-finite values.
struct Decimal {
  constexpr Decimal(double v, int digits = 6) : value(v), significant(digits) {}
  // A float widens on purpose here (printing is not the 1 kHz path): said, not implied.
  constexpr Decimal(float v, int digits = 6) : value(static_cast<double>(v)), significant(digits) {}
  double value;
  int significant;
};

/// Formats numbers onto a Console without newlib stdio (whose printf family pulls the heap
/// into a target image). Formatting only: no state besides the console it writes to.
class ConsoleStream {
 public:
  explicit ConsoleStream(Console& console) : console_(console) {}

  ConsoleStream& operator<<(std::string_view text);
  ConsoleStream& operator<<(const char* text) { return *this << std::string_view(text); }
  ConsoleStream& operator<<(char c) { return *this << std::string_view(&c, 1); }
  // One overload per built-in integer type: int32_t is `long` on arm-none-eabi, int64_t is
  // `long` on x86-64 Linux, so overloads on the <cstdint> aliases would collide on one of them.
  ConsoleStream& operator<<(long long value);
  ConsoleStream& operator<<(unsigned long long value);
  ConsoleStream& operator<<(int value) { return *this << static_cast<long long>(value); }
  ConsoleStream& operator<<(long value) { return *this << static_cast<long long>(value); }
  ConsoleStream& operator<<(unsigned value) {
    return *this << static_cast<unsigned long long>(value);
  }
  ConsoleStream& operator<<(unsigned long value) {
    return *this << static_cast<unsigned long long>(value);
  }
  ConsoleStream& operator<<(Hex hex);
  ConsoleStream& operator<<(Escaped escaped);
  ConsoleStream& operator<<(Decimal decimal);

  Console& console() { return console_; }

 private:
  Console& console_;
};

/// Writes `value` in decimal into `buffer` (no terminator); returns the number of characters.
/// `buffer` must hold 20 characters (the longest uint64).
int format_unsigned(std::uint64_t value, char* buffer);

}  // namespace wiper::hal

#include "hal/console_stream.hpp"

#include <cstdint>
#include <limits>
#include <string_view>

#include "capturing_console.hpp"
#include "hal/tick_source.hpp"
#include "unit_test.hpp"

namespace {

using wiper::hal::Decimal;
using wiper::hal::Hex;

}  // namespace

TEST_GROUP(ConsoleStream) {
  wiper::test::CapturingConsole console;

  template <typename T>
  bool prints(const T& value, std::string_view expected) {
    console.clear();
    wiper::hal::ConsoleStream(console) << value;
    return console.text() == expected;
  }
};

TEST(ConsoleStream, PrintsIntegersAtTheirLimits) {
  CHECK(prints(0, "0"));
  CHECK(prints(-42, "-42"));
  CHECK(prints(std::numeric_limits<long long>::min(), "-9223372036854775808"));
  CHECK(prints(std::numeric_limits<long long>::max(), "9223372036854775807"));
  CHECK(prints(std::numeric_limits<unsigned long long>::max(), "18446744073709551615"));
  CHECK(prints(std::numeric_limits<std::int32_t>::min(), "-2147483648"));
  CHECK(prints(std::numeric_limits<std::uint32_t>::max(), "4294967295"));
}

TEST(ConsoleStream, PrintsHexWithTheAskedDigits) {
  CHECK(prints(Hex{0xDEADBEEFu}, "0xdeadbeef"));
  CHECK(prints(Hex{0x2Au, 2}, "0x2a"));
  CHECK(prints(Hex{0x12345u, 4}, "0x2345"));
  CHECK(prints(Hex{0u}, "0x00000000"));
}

TEST(ConsoleStream, PrintsDecimalsFixedInTheMiddleRange) {
  CHECK(prints(Decimal{3.14159265358979}, "3.14159"));
  CHECK(prints(Decimal{-2.5}, "-2.5"));
  CHECK(prints(Decimal{100.0}, "100"));
  CHECK(prints(Decimal{0.0}, "0"));
  CHECK(prints(Decimal{0.000123456}, "0.000123456"));
  CHECK(prints(Decimal{123456789.0, 9}, "123456789"));
  CHECK(prints(Decimal{1234.5678, 3}, "1230"));
}

TEST(ConsoleStream, RoundsUpAcrossAPowerOfTen) {
  CHECK(prints(Decimal{9.9999999}, "10"));
  CHECK(prints(Decimal{0.099999999}, "0.1"));
}

TEST(ConsoleStream, PrintsScientificOutsideTheMiddleRange) {
  CHECK(prints(Decimal{1e9}, "1e+9"));
  CHECK(prints(Decimal{-6.02214076e23}, "-6.02214e+23"));
  CHECK(prints(Decimal{1.5e-5}, "1.5e-5"));
}

TEST(ConsoleStream, NamesNonFiniteValues) {
  CHECK(prints(Decimal{std::numeric_limits<double>::quiet_NaN()}, "nan"));
  CHECK(prints(Decimal{std::numeric_limits<double>::infinity()}, "inf"));
  CHECK(prints(Decimal{-std::numeric_limits<double>::infinity()}, "-inf"));
}

TEST(ConsoleStream, ChainsTextAndNumbers) {
  console.clear();
  wiper::hal::ConsoleStream(console) << "tick " << 7u << '/' << 1000 << " Hz";
  CHECK(console.text() == "tick 7/1000 Hz");
}

TEST_GROUP(TickArithmetic){};

TEST(TickArithmetic, DifferenceIsRightAcrossTheWrap) {
  UNSIGNED_LONGS_EQUAL(0x20u, wiper::hal::ticks_between(0xFFFFFFF0u, 0x10u));
  UNSIGNED_LONGS_EQUAL(5u, wiper::hal::ticks_between(10u, 15u));
  UNSIGNED_LONGS_EQUAL(0u, wiper::hal::ticks_between(0xFFFFFFFFu, 0xFFFFFFFFu));
}

namespace {

// The byte an escape stands for, read back by the rule (a reference decoder); -1 if malformed.
int unescaped(const char* text, int length) {
  if (length == 1) {
    return text[0] == '\\' ? -1 : static_cast<unsigned char>(text[0]);
  }
  if (text[0] != '\\') {
    return -1;
  }
  if (length == 2) {
    switch (text[1]) {
      case 'n':
        return '\n';
      case 'r':
        return '\r';
      case 't':
        return '\t';
      case '\\':
        return '\\';
      default:
        return -1;
    }
  }
  auto hex = [](char c) { return c >= 'a' ? c - 'a' + 10 : c - '0'; };
  return length == 4 && text[1] == 'x' ? hex(text[2]) * 16 + hex(text[3]) : -1;
}

void check_escape_round_trip(int byte) {
  char out[4] = {};
  const int length = wiper::hal::escape_byte(static_cast<char>(byte), out);
  CHECK(length >= 1 && length <= 4);
  for (int i = 0; i < length; ++i) {
    CHECK(out[i] >= ' ' && out[i] <= '~');  // printable: the message stays one line
  }
  LONGS_EQUAL(byte, unescaped(out, length));
}

}  // namespace

TEST(ConsoleStream, EscapesEveryByteToPrintableCharactersThatReadBack) {
  for (int byte = 0; byte < 256; ++byte) {
    check_escape_round_trip(byte);
  }
  using wiper::hal::Escaped;
  CHECK(prints(Escaped{"plan"}, "plan"));
  CHECK(prints(Escaped{std::string_view("a\r\n\x1b\\\0", 6)}, "a\\r\\n\\x1b\\\\\\x00"));
}

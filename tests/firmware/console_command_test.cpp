#include "console_command.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "unit_test.hpp"

namespace {

using wiper::Status;
using wiper::firmware::parse_number;
using wiper::firmware::parse_point;
using wiper::firmware::parse_unsigned;

// parse_number on `text` refuses with `expected`, or reads `value` (a refusal leaves -7).
void check_number(const char* text, Status expected, double value = -7.0, double tolerance = 0.0) {
  float parsed = -7.0f;
  CHECK_EQUAL(expected, parse_number(text, parsed));
  CHECK_TEXT(std::fabs(static_cast<double>(parsed) - value) <= tolerance, text);
}

}  // namespace

TEST_GROUP(ConsoleCommand){};

TEST(ConsoleCommand, NumbersAreReadAsTheDocumentedDecimalsAndAnythingElseIsRefusedUntouched) {
  check_number("-0.25", Status::ok, -0.25);
  check_number("1e-3", Status::ok, 1e-3, 1e-10);
  check_number("+2.5E2", Status::ok, 250.0);
  check_number(".5", Status::ok, 0.5);
  check_number("3.", Status::ok, 3.0);
  // A zero with a large exponent is zero (found by tests/fuzz/command_line_fuzz: 0 × 10^444
  // was NaN, refused), and so is anything below a float's range.
  check_number("0e444", Status::ok, 0.0);
  check_number("1e-400", Status::ok, 0.0);
  // 10^-271 × 10^300: the exponent applied in steps, each within a double's range.
  std::array<char, 300> tiny{};
  std::size_t at = 0;
  tiny[at++] = '0';
  tiny[at++] = '.';
  for (int k = 0; k < 270; ++k) {
    tiny[at++] = '0';
  }
  for (const char c : {'1', 'e', '3', '0', '0'}) {
    tiny[at++] = c;
  }
  check_number(tiny.data(), Status::ok, 1e29, 1e23);
  check_number("3.5e38", Status::non_finite_input);  // beyond FLT_MAX
  check_number("1e999", Status::non_finite_input);
  check_number("1e100000000", Status::non_finite_input);
  check_number("-1e-100000000", Status::ok, 0.0);
  check_number("0e100000000", Status::ok, 0.0);
  // 400 digits then e-400: the digits beyond the mantissa's 19 only move the point.
  std::array<char, 420> long_mantissa{};
  at = 0;
  long_mantissa[at++] = '1';
  for (int k = 0; k < 399; ++k) {
    long_mantissa[at++] = '0';
  }
  for (const char c : {'e', '-', '3', '9', '9'}) {
    long_mantissa[at++] = c;
  }
  check_number(long_mantissa.data(), Status::ok, 1.0, 1e-6);
  for (const char* bad :
       {"", "-", ".", "e5", "1e", "1e+", "nan", "inf", "0x10", "1,5", "1 ", "--1", "1.2.3"}) {
    check_number(bad, Status::malformed_input);
  }
}

TEST(ConsoleCommand, UnsignedAndPointArgumentsAreCheckedAsWhole) {
  std::uint32_t value = 9;
  CHECK_EQUAL(Status::ok, parse_unsigned("4294967295", value));
  UNSIGNED_LONGS_EQUAL(4294967295u, value);
  value = 9;
  CHECK_EQUAL(Status::out_of_range, parse_unsigned("4294967296", value));
  CHECK_EQUAL(Status::malformed_input, parse_unsigned("-1", value));
  CHECK_EQUAL(Status::malformed_input, parse_unsigned("", value));
  UNSIGNED_LONGS_EQUAL(9u, value);
  wiper::Point2<float> p(1.0f, 2.0f);
  CHECK_EQUAL(Status::ok, parse_point("0.5,-0.25", p));
  DOUBLES_EQUAL(0.5, p.x(), 0.0);
  DOUBLES_EQUAL(-0.25, p.y(), 0.0);
  CHECK_EQUAL(Status::malformed_input, parse_point("0.5", p));
  CHECK_EQUAL(Status::non_finite_input, parse_point("1e39,0", p));
  CHECK_EQUAL(Status::malformed_input, parse_point("0,nan", p));
  DOUBLES_EQUAL(0.5, p.x(), 0.0);
}

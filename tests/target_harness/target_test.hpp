#pragma once

// A minimal unit-test harness for bare-metal images in QEMU, source-compatible with the subset
// of CppUTest that wiper's tests use, so one test file builds against CppUTest on the host and
// against this on target. No heap, no exceptions, no virtual calls: tests register themselves
// through static constructors into an intrusive list.
//
// Differences from CppUTest, by design:
// - A failed check returns from the function it is in (there is no longjmp). Put checks in TEST
//   bodies or in helpers returning void; the test is marked failed either way.
// - TEST_GROUP's setup()/teardown() are found by name, not overridden: write `void setup()`.

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "hal/console.hpp"
#include "hal/console_stream.hpp"

namespace wiper::test {

struct TestCase {
  const char* group;
  const char* name;
  const char* file;
  int line;
  void (*run)();
  TestCase* next = nullptr;
};

/// Adds a test to the run list (called from static constructors, in definition order).
struct Registration {
  explicit Registration(TestCase& test);
};

/// Runs every registered test, prints one line per test and a closing
/// "N passed, N failed" line; returns the number of failed tests (at most 99).
int run_all_tests(hal::Console& console);

// Used by the check macros.
void count_check();
bool current_test_failed();
/// Marks the running test failed and starts a failure report; returns the stream to finish it.
hal::ConsoleStream& begin_failure(const char* file, int line);
void end_failure();
bool doubles_equal(double expected, double actual, double tolerance);
bool strings_equal(const char* expected, const char* actual);

template <typename T>
void describe(hal::ConsoleStream& out, const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    out << (value ? "true" : "false");
  } else if constexpr (std::is_enum_v<T>) {
    if constexpr (requires { to_string(value); }) {
      out << to_string(value);
    } else {
      out << static_cast<long long>(value);
    }
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    out << static_cast<long long>(value);
  } else if constexpr (std::is_integral_v<T>) {
    out << static_cast<unsigned long long>(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    out << hal::Decimal{static_cast<double>(value), 9};
  } else if constexpr (std::is_convertible_v<T, std::string_view>) {
    out << std::string_view(value);
  } else {
    out << "(value)";
  }
}

template <typename E, typename A>
void report_not_equal(const char* file, int line, const char* expression, const E& expected,
                      const A& actual) {
  hal::ConsoleStream& out = begin_failure(file, line);
  out << expression << "\n        expected <";
  describe(out, expected);
  out << "> but was <";
  describe(out, actual);
  out << ">";
  end_failure();
}

}  // namespace wiper::test

#define TEST_GROUP(group) struct WiperTestGroup_##group : ::wiper::test::TestGroupBase

namespace wiper::test {
struct TestGroupBase {
  void setup() {}
  void teardown() {}
};
}  // namespace wiper::test

#define TEST(group, name)                                                            \
  struct WiperTest_##group##_##name final : WiperTestGroup_##group {                 \
    void testBody();                                                                 \
  };                                                                                 \
  static void wiper_test_run_##group##_##name() {                                    \
    WiperTest_##group##_##name test;                                                 \
    test.setup();                                                                    \
    if (!::wiper::test::current_test_failed()) {                                     \
      test.testBody();                                                               \
    }                                                                                \
    test.teardown();                                                                 \
  }                                                                                  \
  static ::wiper::test::TestCase wiper_test_case_##group##_##name{                   \
      #group, #name, __FILE__, __LINE__, &wiper_test_run_##group##_##name};          \
  static const ::wiper::test::Registration wiper_test_registration_##group##_##name{ \
      wiper_test_case_##group##_##name};                                             \
  void WiperTest_##group##_##name::testBody()

#define WIPER_TEST_FAIL(...)                                         \
  do {                                                               \
    ::wiper::test::begin_failure(__FILE__, __LINE__) << __VA_ARGS__; \
    ::wiper::test::end_failure();                                    \
    return;                                                          \
  } while (false)

#define CHECK_TEXT(condition, text)                              \
  do {                                                           \
    ::wiper::test::count_check();                                \
    if (!(condition)) {                                          \
      WIPER_TEST_FAIL("CHECK(" #condition ") failed: " << text); \
    }                                                            \
  } while (false)

#define CHECK(condition)                               \
  do {                                                 \
    ::wiper::test::count_check();                      \
    if (!(condition)) {                                \
      WIPER_TEST_FAIL("CHECK(" #condition ") failed"); \
    }                                                  \
  } while (false)

#define CHECK_TRUE(condition) CHECK(condition)
#define CHECK_FALSE(condition) CHECK(!(condition))
#define FAIL(text) WIPER_TEST_FAIL("FAIL: " << text)

#define WIPER_CHECK_EQUAL_AS(expression, expected_value, actual_value, equal)          \
  do {                                                                                 \
    ::wiper::test::count_check();                                                      \
    const auto& wiper_expected_ = (expected_value);                                    \
    const auto& wiper_actual_ = (actual_value);                                        \
    if (!(equal)) {                                                                    \
      ::wiper::test::report_not_equal(__FILE__, __LINE__, expression, wiper_expected_, \
                                      wiper_actual_);                                  \
      return;                                                                          \
    }                                                                                  \
  } while (false)

#define CHECK_EQUAL(expected, actual)                                               \
  WIPER_CHECK_EQUAL_AS("CHECK_EQUAL(" #expected ", " #actual ")", expected, actual, \
                       wiper_expected_ == wiper_actual_)
#define LONGS_EQUAL(expected, actual)                                                    \
  WIPER_CHECK_EQUAL_AS("LONGS_EQUAL(" #expected ", " #actual ")",                        \
                       static_cast<long long>(expected), static_cast<long long>(actual), \
                       wiper_expected_ == wiper_actual_)
#define UNSIGNED_LONGS_EQUAL(expected, actual)                             \
  WIPER_CHECK_EQUAL_AS("UNSIGNED_LONGS_EQUAL(" #expected ", " #actual ")", \
                       static_cast<unsigned long long>(expected),          \
                       static_cast<unsigned long long>(actual), wiper_expected_ == wiper_actual_)
#define STRCMP_EQUAL(expected, actual)                                                       \
  WIPER_CHECK_EQUAL_AS("STRCMP_EQUAL(" #expected ", " #actual ")",                           \
                       static_cast<const char*>(expected), static_cast<const char*>(actual), \
                       ::wiper::test::strings_equal(wiper_expected_, wiper_actual_))

#define DOUBLES_EQUAL(expected, actual, tolerance)                                              \
  do {                                                                                          \
    ::wiper::test::count_check();                                                               \
    const double wiper_expected_ = static_cast<double>(expected);                               \
    const double wiper_actual_ = static_cast<double>(actual);                                   \
    const double wiper_tolerance_ = static_cast<double>(tolerance);                             \
    if (!::wiper::test::doubles_equal(wiper_expected_, wiper_actual_, wiper_tolerance_)) {      \
      WIPER_TEST_FAIL("DOUBLES_EQUAL(" #expected ", " #actual ", " #tolerance ")\n"             \
                      << "        expected <" << ::wiper::hal::Decimal{wiper_expected_, 9}      \
                      << "> but was <" << ::wiper::hal::Decimal{wiper_actual_, 9}               \
                      << "> threshold used was <" << ::wiper::hal::Decimal{wiper_tolerance_, 9} \
                      << ">");                                                                  \
    }                                                                                           \
  } while (false)

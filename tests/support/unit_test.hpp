#pragma once

// The one test header test files include. Host: CppUTest. Target (WIPER_TARGET_TESTS): the
// bare-metal harness in tests/target_harness, which speaks the same subset of macros:
// TEST_GROUP, TEST, CHECK, CHECK_TEXT, CHECK_TRUE, CHECK_FALSE, CHECK_EQUAL, LONGS_EQUAL,
// UNSIGNED_LONGS_EQUAL, STRCMP_EQUAL, DOUBLES_EQUAL, FAIL. Include it after the code under test.

#include "algo/core/status.hpp"

#if defined(WIPER_TARGET_TESTS)
#include "target_test.hpp"
#else
#include <CppUTest/SimpleString.h>
#include <CppUTest/TestHarness.h>

// Lets CHECK_EQUAL print a Status by name on the host, as the target harness does.
inline SimpleString StringFrom(wiper::Status status) {
  return wiper::to_string(status);
}
#endif

// Proves the target harness can fail: one test passes, three fail in different ways. The
// platform test expects exit status 3 and the summary "1 passed, 3 failed" (see CMakeLists).

#include "unit_test.hpp"

TEST_GROUP(Probe){};

TEST(Probe, Passes) {
  CHECK(1 + 1 == 2);
}

TEST(Probe, FailingCheck) {
  const int two = 2;
  CHECK(two == 3);
  FAIL("a failed CHECK must end the test before this line");
}

TEST(Probe, FailingEqual) {
  LONGS_EQUAL(2, 3);
}

TEST(Probe, FailingDoubles) {
  DOUBLES_EQUAL(1.0, 1.5, 0.25);
}

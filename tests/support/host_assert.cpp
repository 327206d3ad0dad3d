// In host tests a broken invariant (WIPER_ASSERT, eigen_assert) fails the running test with
// its location, instead of ending the whole runner.

#include <cstdlib>

#include <CppUTest/TestHarness.h>

#include "algo/core/assert.hpp"

namespace wiper {

void assertion_failed(const char* expression, const char* file, int line) {
  const SimpleString message = StringFromFormat("assertion failed: %s", expression);
  UtestShell::getCurrent()->fail(message.asCharString(), file, static_cast<size_t>(line));
  std::abort();  // fail() does not return; this keeps [[noreturn]] honest if it ever did
}

}  // namespace wiper

// In a fuzzer a broken invariant (WIPER_ASSERT, eigen_assert) is a finding: said, then abort(),
// which libFuzzer keeps as a crashing input.
#include <cstdio>
#include <cstdlib>

#include "algo/core/assert.hpp"

namespace wiper {

void assertion_failed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: assertion failed: %s\n", file, line, expression);
  std::abort();
}

}  // namespace wiper

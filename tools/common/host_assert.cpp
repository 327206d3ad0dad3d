// Host tools report a broken invariant (WIPER_ASSERT, eigen_assert) like any fatal error: one
// line on stderr and exit status 3.

#include <cstdio>
#include <cstdlib>

#include "algo/core/assert.hpp"

namespace wiper {

void assertion_failed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "internal error: %s at %s:%d\n", expression, file, line);
  std::exit(3);
}

}  // namespace wiper

// A broken invariant must stop the image with the assertion exit code and say where.

#include "algo/core/assert.hpp"
#include "board/board.hpp"

int main() {
  wiper::board::init();
  volatile int two = 2;
  WIPER_ASSERT(two == 3);
  return 0;  // not reached
}

// Allocates on purpose. Built only by the no-heap gate's test, which expects the link to fail
// with undefined references to the wrapped allocator symbols.

#include <cstdlib>

#include "board/board.hpp"

namespace {
void* volatile g_keep_malloc;
int* volatile g_keep_new;
}  // namespace

int main() {
  wiper::board::init();
  g_keep_malloc = std::malloc(16);
  g_keep_new = new int(3);
  return g_keep_malloc != nullptr && g_keep_new != nullptr ? 0 : 1;
}

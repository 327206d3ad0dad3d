// Recurses until the stack runs into the MPU's guard (issue 21). The push into the guard must
// end in a reported HardFault (the MemManage fault escalated: HFSR.FORCED, CFSR.DACCVIOL with
// the address in MMFAR, in the guard) that names the overflow, exit 101. Without the guard the
// stack runs on below RAM's start (QEMU maps memory there; on the stm32h743 it is reserved
// space, where the HardFault's own entry cannot push its frame and the core locks up).

#include <cstdint>

#include "board/board.hpp"
#include "hal/console_stream.hpp"

namespace {

volatile std::uint32_t g_deepest = 0;
volatile std::uint32_t g_limit = UINT32_MAX;  // never reached: the stack ends first

// A 64-byte frame per call, used after the call returns, so the compiler can neither drop the
// frame nor turn the recursion into a loop.
[[gnu::noinline]] std::uint32_t descend(std::uint32_t depth) {
  volatile std::uint32_t locals[16];
  locals[depth % 16] = depth;
  g_deepest = depth;
  if (depth == g_limit) {
    return 0;
  }
  return descend(depth + 1) + locals[depth % 16];
}

}  // namespace

int main() {
  using namespace wiper;
  board::init();
  const board::StackUsage stack = board::stack_usage();
  hal::ConsoleStream(board::console())
      << "descending into a " << stack.size_bytes << "-byte stack with a " << stack.guard_bytes
      << "-byte guard\n";
  board::console().flush();
  return static_cast<int>(descend(0));
}

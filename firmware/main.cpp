// wiper firmware entry point: bring the board up, greet, self-check.

#include "board/board.hpp"
#include "hal/console_stream.hpp"
#include "self_check.hpp"

int main() {
  using namespace wiper;
  board::init();
  hal::ConsoleStream out(board::console());
  const board::BoardInfo& info = board::info();
  out << "wiper " << WIPER_VERSION << " on " << info.name << " (" << info.cpu << ", FPU "
      << info.fpu << ")\n";

  const bool passed = firmware::run_self_check(board::console(), board::ticks(), board::serial());

  const board::StackUsage stack = board::stack_usage();
  if (stack.size_bytes > 0) {
    out << "stack: " << stack.used_bytes << " of " << stack.size_bytes << " bytes used\n";
  }
  board::console().flush();
  return passed ? 0 : 1;
}

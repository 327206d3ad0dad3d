// The small C/C++ runtime hooks a freestanding image needs, each routed to a fatal exit so that
// nothing falls through to newlib's versions (which would pull stdio and the heap).

#include "algo/core/assert.hpp"
#include "hal/console_stream.hpp"
#include "startup.hpp"

using wiper::board::ExitCode;

extern "C" [[noreturn]] void abort() {
  wiper::board::cortex_m::begin_fatal_report();
  wiper::hal::ConsoleStream(wiper::board::console()) << "\n*** abort\n";
  wiper::board::cortex_m::fatal_exit(ExitCode::aborted);
}

extern "C" [[noreturn]] void __cxa_pure_virtual() {
  wiper::board::cortex_m::begin_fatal_report();
  wiper::hal::ConsoleStream(wiper::board::console()) << "\n*** pure virtual call\n";
  wiper::board::cortex_m::fatal_exit(ExitCode::aborted);
}

namespace wiper {

void assertion_failed(const char* expression, const char* file, int line) {
  board::cortex_m::begin_fatal_report();
  hal::ConsoleStream(board::console())
      << "\n*** assertion failed: " << expression << "\n    at " << file << ':' << line << '\n';
  board::cortex_m::fatal_exit(ExitCode::assertion_failed);
}

}  // namespace wiper

#pragma once

#include "board/board.hpp"

// Reset, the vector table, fault reporting and the stack watermark, common to every Cortex-M
// board. The board's own code supplies console() (used to report faults) and core setup.

namespace wiper::board::cortex_m {

/// Bytes of the main stack touched since reset (the stack is painted by Reset_Handler).
StackUsage stack_usage();

/// True if the lowest stack word no longer holds the paint: the stack has overflowed.
bool stack_overflowed();

/// Flushes the console and exits through semihosting with `code`.
[[noreturn]] void fatal_exit(ExitCode code);

}  // namespace wiper::board::cortex_m

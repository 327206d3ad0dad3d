#pragma once

#include <cstdint>

#include "board/board.hpp"

// Reset, the vector table, fault reporting and the stack watermark, common to every Cortex-M
// board. The board's own code supplies console() (used to report faults) and core setup.
// faults.cpp has the fault handlers and the watermark; each board supplies its vector table,
// Reset_Handler and fatal_exit (startup.cpp here, for the MPS2 boards).

namespace wiper::board::cortex_m {

/// What Reset_Handler paints the free stack with ("WIPR"), for the high-water mark.
inline constexpr std::uint32_t kStackPaint = 0x57495052u;

/// Bytes of the main stack touched since reset (the stack is painted by Reset_Handler).
StackUsage stack_usage();

/// True if the stack's lowest word, just above the MPU's guard, lost its paint: the stack reached
/// its guard (or, on a core without an MPU, overflowed).
bool stack_overflowed();

/// Called first by every fatal path (fault handlers, assert, abort): from here on the console
/// keeps a started watchdog from firing while the report drains, however long the report (a
/// 50 ms watchdog cut a console of 115 200 baud after ~570 bytes, and a repeatable fault
/// became a silent reboot loop). Its feeding stops with fatal_exit(), so the watchdog then
/// resets the board on hardware as it would have.
void begin_fatal_report();

/// Flushes the console and ends the program with `code`: through semihosting on the QEMU
/// boards, as the board documents on hardware.
[[noreturn]] void fatal_exit(ExitCode code);

}  // namespace wiper::board::cortex_m

// Handlers every Cortex-M vector table names.
extern "C" {
void HardFault_Handler();             // faults.cpp
[[noreturn]] void Default_Handler();  // faults.cpp
void SysTick_Handler();               // systick.cpp
void PendSV_Handler();                // deferred.cpp
}

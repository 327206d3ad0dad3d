#pragma once

#include <cstdint>

// ARM semihosting (ARM DUI0471, "Semihosting operations") on M-profile: BKPT 0xAB with the
// operation in r0 and its argument in r1. QEMU serves it with -semihosting-config enable=on.
// Without a debugger or QEMU a BKPT faults: never link this into an image for real hardware.

namespace wiper::board::semihosting {

/// Writes a NUL-terminated string to the host's console (SYS_WRITE0).
void write0(const char* text);

/// Ends the program with `status` (SYS_EXIT_EXTENDED: QEMU exits with exactly this status,
/// where SYS_EXIT could only say 0 or 1).
[[noreturn]] void exit(int status);

}  // namespace wiper::board::semihosting

#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

// ARM semihosting (ARM DUI0471, "Semihosting operations") on M-profile: BKPT 0xAB with the
// operation in r0 and its argument in r1. QEMU serves it with -semihosting-config enable=on.
// Without a debugger or QEMU a BKPT faults: never link this into an image for real hardware.

namespace wiper::board::semihosting {

/// Writes a NUL-terminated string to the host's console (SYS_WRITE0).
void write0(const char* text);

/// Opens a host file (SYS_OPEN; `mode` as in ARM DUI0471: 0 "r", 4 "w"); a handle, or -1.
int open(const char* path, int mode);
/// SYS_WRITE: true if every byte was written.
bool write(int handle, std::span<const std::byte> bytes);
/// SYS_READ: the bytes read (0 at end of file). Blocks as the host's read() does.
std::size_t read(int handle, std::span<std::byte> buffer);
/// SYS_GET_CMDLINE: the command line QEMU was given with -append, NUL-terminated in `out`;
/// false if there is none or it does not fit.
bool command_line(std::span<char> out);

/// Ends the program with `status` (SYS_EXIT_EXTENDED: QEMU exits with exactly this status,
/// where SYS_EXIT could only say 0 or 1).
[[noreturn]] void exit(int status);

}  // namespace wiper::board::semihosting

#pragma once

#include <cstddef>
#include <cstdint>

// What distinguishes one MPS2 board from another here comes from its board.cmake, as compile
// definitions set by wiper_add_mps2_board(); the rest is common to the AN385, AN386 and AN500.
namespace wiper::board::config {

inline constexpr const char* kName = WIPER_BOARD_NAME;
inline constexpr const char* kCpu = WIPER_BOARD_CPU_NAME;
inline constexpr const char* kFpu = WIPER_BOARD_FPU;
inline constexpr std::uint32_t kCoreHz = 25'000'000;          // QEMU hw/arm/mps2.c SYSCLK_FRQ
inline constexpr std::uintptr_t kUart0Base = 0x40004000u;     // the bus
inline constexpr std::uintptr_t kUart1Base = 0x40005000u;     // the command port
inline constexpr std::uintptr_t kTimer0Base = 0x40000000;     // CMSDK APB timer 0
inline constexpr std::uintptr_t kWatchdogBase = 0x40008000u;  // CMSDK APB watchdog
inline constexpr std::size_t kStorageSectorBytes = 4096;

}  // namespace wiper::board::config

#pragma once

#include <cstdint>

// Arm MPS2 with the AN500 FPGA image: Cortex-M7 (double-precision FPU), emulated by QEMU.
namespace wiper::board::config {

inline constexpr const char* kName = "mps2-an500";
inline constexpr const char* kCpu = "cortex-m7";
inline constexpr const char* kFpu = "double";
inline constexpr std::uint32_t kCoreHz = 25'000'000;  // QEMU hw/arm/mps2.c SYSCLK_FRQ
inline constexpr std::uintptr_t kUart0Base = 0x40004000u;

}  // namespace wiper::board::config

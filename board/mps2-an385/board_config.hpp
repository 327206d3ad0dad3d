#pragma once

#include <cstdint>

// Arm MPS2 with the AN385 FPGA image: Cortex-M3 (no FPU), emulated by QEMU.
namespace wiper::board::config {

inline constexpr const char* kName = "mps2-an385";
inline constexpr const char* kCpu = "cortex-m3";
inline constexpr const char* kFpu = "none";
inline constexpr std::uint32_t kCoreHz = 25'000'000;  // QEMU hw/arm/mps2.c SYSCLK_FRQ
inline constexpr std::uintptr_t kUart0Base = 0x40004000u;

}  // namespace wiper::board::config

#pragma once

#include <cstdint>

// Arm MPS2 with the AN386 FPGA image: Cortex-M4F (single-precision FPU), emulated by QEMU.
namespace wiper::board::config {

inline constexpr const char* kName = "mps2-an386";
inline constexpr const char* kCpu = "cortex-m4f";
inline constexpr const char* kFpu = "single";
inline constexpr std::uint32_t kCoreHz = 25'000'000;  // QEMU hw/arm/mps2.c SYSCLK_FRQ
inline constexpr std::uintptr_t kUart0Base = 0x40004000u;

}  // namespace wiper::board::config

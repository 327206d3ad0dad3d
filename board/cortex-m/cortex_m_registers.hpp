#pragma once

#include <cstdint>

// System Control Space registers shared by all ARMv7-M cores (ARMv7-M ARM, B3.2). Only board/
// touches registers; names follow the architecture manual.

namespace wiper::board::cortex_m {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// SysTick (B3.3)
constexpr std::uintptr_t kSystCsr = 0xE000E010u;
constexpr std::uintptr_t kSystRvr = 0xE000E014u;
constexpr std::uintptr_t kSystCvr = 0xE000E018u;
constexpr std::uint32_t kSystCsrEnable = 1u << 0;
constexpr std::uint32_t kSystCsrTickInt = 1u << 1;
constexpr std::uint32_t kSystCsrClkSourceCore = 1u << 2;
constexpr std::uint32_t kSystRvrMax = 0x00FFFFFFu;

// System control block
constexpr std::uintptr_t kScbIcsr = 0xE000ED04u;    // interrupt control and state
constexpr std::uintptr_t kScbShpr3 = 0xE000ED20u;   // SysTick (bits 31:24) and PendSV priority
constexpr std::uintptr_t kNvicIser0 = 0xE000E100u;  // interrupt set-enable, IRQs 0-31
constexpr std::uintptr_t kNvicIpr0 = 0xE000E400u;   // interrupt priorities, a byte per IRQ
constexpr std::uint32_t kIcsrPendStSet = 1u << 26;  // SysTick exception pending
constexpr std::uintptr_t kScbCpacr = 0xE000ED88u;   // coprocessor access (CP10/CP11 = FPU)
constexpr std::uintptr_t kScbCfsr = 0xE000ED28u;    // configurable fault status (MMFSR|BFSR|UFSR)
constexpr std::uintptr_t kScbHfsr = 0xE000ED2Cu;    // HardFault status
constexpr std::uintptr_t kScbMmfar = 0xE000ED34u;   // MemManage fault address
constexpr std::uintptr_t kScbBfar = 0xE000ED38u;    // BusFault address
constexpr std::uint32_t kCpacrCp10Cp11Full = 0xFu << 20;

}  // namespace wiper::board::cortex_m

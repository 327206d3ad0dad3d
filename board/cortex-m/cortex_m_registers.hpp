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
constexpr std::uint32_t kCfsrMstkerr = 1u << 4;  // MemManage on the exception frame's push
constexpr std::uint32_t kCfsrStkerr = 1u << 12;  // BusFault on the exception frame's push

// Memory protection unit, PMSAv7 (B3.5)
constexpr std::uintptr_t kMpuType = 0xE000ED90u;  // DREGION (bits 15:8): data regions, 0 = none
constexpr std::uintptr_t kMpuCtrl = 0xE000ED94u;
constexpr std::uintptr_t kMpuRnr = 0xE000ED98u;   // region number the next two registers select
constexpr std::uintptr_t kMpuRbar = 0xE000ED9Cu;  // region base address
constexpr std::uintptr_t kMpuRasr = 0xE000EDA0u;  // region attributes and size
constexpr std::uint32_t kMpuCtrlEnable = 1u << 0;
constexpr std::uint32_t kMpuCtrlPrivDefEna = 1u << 2;  // the default map where no region is

}  // namespace wiper::board::cortex_m

#pragma once

#include <cstdint>

namespace wiper::board::stm32h743 {

/// Where the core clock comes from after start_clocks().
enum class ClockSource : std::uint8_t {
  pll_from_hse,  ///< PLL1 from the 8 MHz HSE bypass input (the ST-LINK's MCO on the Nucleo)
  pll_from_hsi,  ///< PLL1 from the internal 64 MHz RC: the HSE did not start
  hsi,           ///< the internal 64 MHz RC alone: PLL1 did not lock
};

/// The clock tree as it runs: the core, and the APB clocks that feed the USARTs' kernels.
struct Clocks {
  ClockSource source = ClockSource::hsi;
  std::uint32_t core_hz = 0;   ///< sys_ck = CPU clock = SysTick and DWT clock
  std::uint32_t pclk1_hz = 0;  ///< APB1 (USART2/3, UART4/5/7/8)
  std::uint32_t pclk2_hz = 0;  ///< APB2 (USART1/6)
  /// The step whose ready flag never came, for the console to report once it runs (init()
  /// starts the clocks before any UART); nullptr when every step completed.
  const char* fault = nullptr;
};

/// Runs the chip at its full speed: LDO supply, PLL1 from the HSE at 480 MHz with VOS0 on
/// silicon revision V, at 400 MHz with VOS1 on older revisions (their limit); HCLK = core / 2,
/// every APB = HCLK / 2; flash wait states for that HCLK (RM0433, flash table of wait states).
/// Never fails: without an HSE it runs PLL1 from the HSI at the same frequencies; if the supply,
/// the core voltage, PLL1 or the switch to it does not complete it stays on (or returns to) the
/// 64 MHz HSI with every divider at 1 and PLL1 off. The result says which, and which step
/// failed. Silicon revision V and later (REV_ID ≥ 0x2003) run at 480 MHz. Call once, at reset.
Clocks start_clocks();

}  // namespace wiper::board::stm32h743

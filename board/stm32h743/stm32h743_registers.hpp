#pragma once

#include <cstdint>

// The STM32H743 registers this board touches, from RM0433 (STM32H742/743/753/750 reference
// manual, rev 8) and PM0253 (Cortex-M7 programming manual). Only what is used is defined, with
// the manual's register and bit names; offsets are from the peripheral's base.

namespace wiper::board::stm32h743 {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// Reads a register for the read's sake: a write to the RCC has taken effect once it can be
/// read back (RM0433, the delay after enabling a peripheral clock).
inline void read_back(std::uintptr_t address) {
  [[maybe_unused]] const std::uint32_t value = reg(address);
}

// Memory map (RM0433, memory map and register boundary addresses)
constexpr std::uintptr_t kFlashBank1 = 0x08000000u;
constexpr std::uintptr_t kFlashBank2 = 0x08100000u;
constexpr std::uint32_t kFlashBankBytes = 1024u * 1024u;
constexpr std::uint32_t kFlashSectorBytes = 128u * 1024u;
constexpr std::uint32_t kFlashWordBytes = 32;  // 256 bits + 10 ECC bits, programmed once

// Cortex-M7 core (PM0253: SCB, cache maintenance, NVIC; ARMv7-M ARM: DWT)
constexpr std::uintptr_t kScbVtor = 0xE000ED08u;
constexpr std::uintptr_t kScbAircr = 0xE000ED0Cu;
constexpr std::uint32_t kAircrVectKey = 0x05FAu << 16;
constexpr std::uint32_t kAircrSysResetReq = 1u << 2;
constexpr std::uintptr_t kScbShprSysTick = 0xE000ED23u;  // SysTick's priority byte (SHPR3)
constexpr std::uintptr_t kScbCcr = 0xE000ED14u;
constexpr std::uint32_t kCcrBfhfnmign = 1u << 8;  // priority -1/-2 code ignores data BusFaults
constexpr std::uint32_t kCcrDc = 1u << 16;
constexpr std::uint32_t kCcrIc = 1u << 17;
constexpr std::uint32_t kCfsrBfsrMask = 0xFFu << 8;  // BusFault status byte of CFSR
constexpr std::uintptr_t kScbCcsidr = 0xE000ED80u;
constexpr std::uintptr_t kScbCsselr = 0xE000ED84u;
constexpr std::uintptr_t kScbIciallu = 0xE000EF50u;
constexpr std::uintptr_t kScbDcimvac = 0xE000EF5Cu;
constexpr std::uintptr_t kScbDcisw = 0xE000EF60u;
constexpr std::uint32_t kCacheLineBytes = 32;
constexpr std::uintptr_t kNvicIser = 0xE000E100u;  // + 4 per 32 interrupts
constexpr std::uintptr_t kNvicIpr = 0xE000E400u;   // one byte per interrupt, top 4 bits used
constexpr std::uintptr_t kDemcr = 0xE000EDFCu;
constexpr std::uint32_t kDemcrTrcena = 1u << 24;
constexpr std::uintptr_t kDwtCtrl = 0xE0001000u;
constexpr std::uint32_t kDwtCtrlCyccntena = 1u << 0;
constexpr std::uintptr_t kDwtCyccnt = 0xE0001004u;
constexpr std::uintptr_t kDwtLar = 0xE0001FB0u;  // the M7's DWT ignores writes until unlocked
constexpr std::uint32_t kDwtLarKey = 0xC5ACCE55u;

/// Turns the DWT cycle counter on (trace enable, the M7's lock, CYCCNTENA); it keeps counting.
inline void enable_cycle_counter() {
  reg(kDemcr) = reg(kDemcr) | kDemcrTrcena;
  reg(kDwtLar) = kDwtLarKey;
  reg(kDwtCtrl) = reg(kDwtCtrl) | kDwtCtrlCyccntena;
}

// Interrupt numbers (RM0433, NVIC vector table)
constexpr std::uint32_t kIrqUsart1 = 37;
constexpr std::uint32_t kIrqUsart3 = 39;
constexpr std::uint32_t kIrqCount = 150;

// RCC (RM0433, RCC registers), in D3's AHB4
constexpr std::uintptr_t kRcc = 0x58024400u;
constexpr std::uintptr_t kRccCr = kRcc + 0x000;
constexpr std::uint32_t kCrHsion = 1u << 0;
constexpr std::uint32_t kCrHseon = 1u << 16;
constexpr std::uint32_t kCrHserdy = 1u << 17;
constexpr std::uint32_t kCrHsebyp = 1u << 18;
constexpr std::uint32_t kCrPll1on = 1u << 24;
constexpr std::uint32_t kCrPll1rdy = 1u << 25;
constexpr std::uintptr_t kRccCfgr = kRcc + 0x010;
constexpr std::uint32_t kCfgrSwMask = 0x7u << 0;
constexpr std::uint32_t kCfgrSwPll1 = 0x3u << 0;
constexpr std::uint32_t kCfgrSwHsi = 0x0u << 0;
constexpr std::uint32_t kCfgrSwsMask = 0x7u << 3;
constexpr std::uint32_t kCfgrSwsPll1 = 0x3u << 3;
constexpr std::uint32_t kCfgrSwsHsi = 0x0u << 3;
constexpr std::uint32_t kCfgrMco2preShift = 25;  // 4 bits: MCO2 = source / MCO2PRE (1..15)
constexpr std::uint32_t kCfgrMco2preMask = 0xFu << kCfgrMco2preShift;
constexpr std::uint32_t kCfgrMco2Mask = 0x7u << 29;  // MCO2's source, 0: sys_ck
constexpr std::uintptr_t kRccD1cfgr = kRcc + 0x018;
constexpr std::uint32_t kD1cfgrHpreMask = 0xFu << 0;
constexpr std::uint32_t kD1cfgrHpreDiv2 = 0x8u << 0;  // AHB (HCLK) = sys_ck / 2
constexpr std::uint32_t kD1cfgrD1ppreMask = 0x7u << 4;
constexpr std::uint32_t kD1cfgrD1ppreDiv2 = 0x4u << 4;  // APB3 = HCLK / 2
constexpr std::uint32_t kD1cfgrD1cpreMask = 0xFu << 8;  // 0: core = sys_ck
constexpr std::uintptr_t kRccD2cfgr = kRcc + 0x01C;
constexpr std::uint32_t kD2cfgrD2ppre1Mask = 0x7u << 4;
constexpr std::uint32_t kD2cfgrD2ppre1Div2 = 0x4u << 4;  // APB1 = HCLK / 2
constexpr std::uint32_t kD2cfgrD2ppre2Mask = 0x7u << 8;
constexpr std::uint32_t kD2cfgrD2ppre2Div2 = 0x4u << 8;  // APB2 = HCLK / 2
constexpr std::uintptr_t kRccD3cfgr = kRcc + 0x020;
constexpr std::uint32_t kD3cfgrD3ppreMask = 0x7u << 4;
constexpr std::uint32_t kD3cfgrD3ppreDiv2 = 0x4u << 4;  // APB4 = HCLK / 2
constexpr std::uintptr_t kRccPllckselr = kRcc + 0x028;
constexpr std::uint32_t kPllckselrPllsrcMask = 0x3u << 0;
constexpr std::uint32_t kPllckselrPllsrcHsi = 0x0u << 0;
constexpr std::uint32_t kPllckselrPllsrcHse = 0x2u << 0;
constexpr std::uint32_t kPllckselrDivm1Shift = 4;  // 6 bits, the divider itself (0 = off)
constexpr std::uint32_t kPllckselrDivm1Mask = 0x3Fu << kPllckselrDivm1Shift;
constexpr std::uintptr_t kRccPllcfgr = kRcc + 0x02C;
constexpr std::uint32_t kPllcfgrPll1fracen = 1u << 0;
constexpr std::uint32_t kPllcfgrPll1vcosel = 1u << 1;  // 0: wide VCO, 192..960 MHz
constexpr std::uint32_t kPllcfgrPll1rgeMask = 0x3u << 2;
constexpr std::uint32_t kPllcfgrPll1rge8To16Mhz = 0x3u << 2;
constexpr std::uint32_t kPllcfgrDivp1en = 1u << 16;
constexpr std::uint32_t kPllcfgrDivq1en = 1u << 17;
constexpr std::uint32_t kPllcfgrDivr1en = 1u << 18;
constexpr std::uintptr_t kRccPll1divr = kRcc + 0x030;  // each field holds divider - 1
constexpr std::uint32_t kPll1divrN1Shift = 0;          // 9 bits
constexpr std::uint32_t kPll1divrP1Shift = 9;          // 7 bits
constexpr std::uint32_t kPll1divrQ1Shift = 16;         // 7 bits
constexpr std::uint32_t kPll1divrR1Shift = 24;         // 7 bits
constexpr std::uintptr_t kRccD2ccip2r = kRcc + 0x054;
constexpr std::uint32_t kD2ccip2rUsart234578selMask = 0x7u << 0;  // 0: rcc_pclk1
constexpr std::uint32_t kD2ccip2rUsart16selMask = 0x7u << 3;      // 0: rcc_pclk2
constexpr std::uintptr_t kRccAhb4enr = kRcc + 0x0E0;
constexpr std::uint32_t kAhb4enrGpioben = 1u << 1;
constexpr std::uint32_t kAhb4enrGpiocen = 1u << 2;
constexpr std::uint32_t kAhb4enrGpioden = 1u << 3;
constexpr std::uintptr_t kRccRsr = kRcc + 0x0D0;  // reset causes, kept until RMVF clears them
constexpr std::uint32_t kRsrRmvf = 1u << 16;
constexpr std::uint32_t kRsrIwdg1rstf = 1u << 26;
constexpr std::uintptr_t kRccApb1lenr = kRcc + 0x0E8;
constexpr std::uint32_t kApb1lenrUsart3en = 1u << 18;
constexpr std::uintptr_t kRccApb2enr = kRcc + 0x0F0;
constexpr std::uint32_t kApb2enrUsart1en = 1u << 4;
constexpr std::uintptr_t kRccApb4enr = kRcc + 0x0F4;
constexpr std::uint32_t kApb4enrSyscfgen = 1u << 1;

// PWR (RM0433, PWR registers)
constexpr std::uintptr_t kPwr = 0x58024800u;
constexpr std::uintptr_t kPwrCsr1 = kPwr + 0x04;
constexpr std::uint32_t kCsr1Actvosrdy = 1u << 13;
constexpr std::uint32_t kCsr1ActvosShift = 14;  // 2 bits, the voltage scale in force: 3 = VOS1
constexpr std::uintptr_t kPwrCr3 = kPwr + 0x0C;
constexpr std::uint32_t kCr3Bypass = 1u << 0;
constexpr std::uint32_t kCr3Ldoen = 1u << 1;
constexpr std::uint32_t kCr3Scuen = 1u << 2;
constexpr std::uintptr_t kPwrD3cr = kPwr + 0x18;
constexpr std::uint32_t kD3crVosrdy = 1u << 13;
constexpr std::uint32_t kD3crVosMask = 0x3u << 14;
constexpr std::uint32_t kD3crVosScale1 = 0x3u << 14;

// SYSCFG (RM0433, SYSCFG registers)
constexpr std::uintptr_t kSyscfg = 0x58000400u;
constexpr std::uintptr_t kSyscfgPwrcr = kSyscfg + 0x2C;
constexpr std::uint32_t kPwrcrOden = 1u << 0;  // overdrive: VOS1 becomes VOS0 (revision V)

// DBGMCU (RM0433, microcontroller debug unit)
constexpr std::uintptr_t kDbgmcuIdc = 0x5C001000u;
constexpr std::uint32_t kIdcRevIdShift = 16;
constexpr std::uint32_t kRevIdV = 0x2003u;  // silicon revision V: 480 MHz at VOS0
constexpr std::uint32_t kRevIdFirstWithoutAxiErratum = 0x2000u;  // revision Y is 0x1003

// AXI interconnect (RM0433, AXI interconnect registers): target 7 is the AXI SRAM.
constexpr std::uintptr_t kAxiTarg7FnMod = 0x51008108u;
constexpr std::uint32_t kFnModReadIssOverride = 1u << 0;  // read issuing capability 1
constexpr std::uintptr_t kDbgmcuApb4fz1 = 0x5C001054u;
constexpr std::uint32_t kApb4fz1WdgLsd1 = 1u << 18;  // IWDG1 stops while the core is halted

// Embedded flash (RM0433, FLASH registers): bank 1's at 0x000, bank 2's at 0x100
constexpr std::uintptr_t kFlash = 0x52002000u;
constexpr std::uintptr_t kFlashAcr = kFlash + 0x000;
constexpr std::uint32_t kAcrLatencyMask = 0xFu << 0;
constexpr std::uint32_t kAcrWrhighfreqShift = 4;
constexpr std::uint32_t kAcrWrhighfreqMask = 0x3u << kAcrWrhighfreqShift;
constexpr std::uintptr_t kFlashKeyr2 = kFlash + 0x104;
constexpr std::uint32_t kFlashKey1 = 0x45670123u;
constexpr std::uint32_t kFlashKey2 = 0xCDEF89ABu;
constexpr std::uintptr_t kFlashCr2 = kFlash + 0x10C;
constexpr std::uint32_t kFlashCrLock = 1u << 0;
constexpr std::uint32_t kFlashCrPg = 1u << 1;
constexpr std::uint32_t kFlashCrSer = 1u << 2;
constexpr std::uint32_t kFlashCrPsizeMask = 0x3u << 4;
constexpr std::uint32_t kFlashCrPsizeX64 = 0x3u << 4;  // 64-bit parallelism (VDD 2.7..3.6 V)
constexpr std::uint32_t kFlashCrStart = 1u << 7;
constexpr std::uint32_t kFlashCrSnbShift = 8;  // 3 bits: sector within the bank
constexpr std::uint32_t kFlashCrSnbMask = 0x7u << kFlashCrSnbShift;
constexpr std::uintptr_t kFlashSr2 = kFlash + 0x110;
constexpr std::uint32_t kFlashSrBsy = 1u << 0;
constexpr std::uint32_t kFlashSrWbne = 1u << 1;
constexpr std::uint32_t kFlashSrQw = 1u << 2;
constexpr std::uint32_t kFlashSrWrperr = 1u << 17;
constexpr std::uint32_t kFlashSrPgserr = 1u << 18;
constexpr std::uint32_t kFlashSrStrberr = 1u << 19;
constexpr std::uint32_t kFlashSrIncerr = 1u << 21;
constexpr std::uint32_t kFlashSrOperr = 1u << 22;
constexpr std::uint32_t kFlashSrRdperr = 1u << 23;
constexpr std::uint32_t kFlashSrRdserr = 1u << 24;
constexpr std::uint32_t kFlashSrSneccerr = 1u << 25;
constexpr std::uint32_t kFlashSrDbeccerr = 1u << 26;
constexpr std::uintptr_t kFlashCcr2 = kFlash + 0x114;  // same bit positions as SR, write 1 to clear
// FAIL_ECC_ADDR2: the flash word, counted from the bank's start, of the first ECC error since
// the flags were last cleared.
constexpr std::uintptr_t kFlashEccFa2r = kFlash + 0x160;
constexpr std::uint32_t kEccFailWordMask = 0x7FFFu;
constexpr std::uint32_t kFlashSrWriteErrors =
    kFlashSrWrperr | kFlashSrPgserr | kFlashSrStrberr | kFlashSrIncerr | kFlashSrOperr;
constexpr std::uint32_t kFlashSrAllFlags = (1u << 16) | kFlashSrWriteErrors | kFlashSrRdperr |
                                           kFlashSrRdserr | kFlashSrSneccerr | kFlashSrDbeccerr;

// GPIO (RM0433, GPIO registers): ports A..K, 0x400 apart
constexpr std::uintptr_t kGpioB = 0x58020400u;
constexpr std::uintptr_t kGpioC = 0x58020800u;
constexpr std::uintptr_t kGpioD = 0x58020C00u;
constexpr std::uintptr_t kGpioModer = 0x00;    // 2 bits per pin, 0b10 = alternate function
constexpr std::uintptr_t kGpioOspeedr = 0x08;  // 2 bits per pin, 0b10 = high speed
constexpr std::uintptr_t kGpioPupdr = 0x0C;    // 2 bits per pin, 0b01 = pull-up
constexpr std::uintptr_t kGpioAfrl = 0x20;     // 4 bits per pin, pins 0..7
constexpr std::uintptr_t kGpioAfrh = 0x24;     // pins 8..15

// USART (RM0433, USART registers; FIFO-mode bit names)
constexpr std::uintptr_t kUsart1 = 0x40011000u;  // APB2
constexpr std::uintptr_t kUsart3 = 0x40004800u;  // APB1
constexpr std::uintptr_t kUsartCr1 = 0x00;
constexpr std::uint32_t kCr1Ue = 1u << 0;
constexpr std::uint32_t kCr1Re = 1u << 2;
constexpr std::uint32_t kCr1Te = 1u << 3;
constexpr std::uint32_t kCr1Over8 = 1u << 15;
constexpr std::uint32_t kCr1Rtoie = 1u << 26;
constexpr std::uint32_t kCr1Fifoen = 1u << 29;
constexpr std::uintptr_t kUsartCr2 = 0x04;
constexpr std::uint32_t kCr2Rtoen = 1u << 23;
constexpr std::uintptr_t kUsartCr3 = 0x08;
// FIFO thresholds, 3 bits each: 0 to 4 are 1/8, 1/4, 1/2, 3/4 and 7/8 of the 16-byte FIFO.
// RXFT: that many bytes received. TXFT: that many of the transmit FIFO's places empty.
constexpr std::uint32_t kCr3Txftie = 1u << 23;
constexpr std::uint32_t kCr3RxftcfgShift = 25;
constexpr std::uint32_t kCr3Rxftie = 1u << 28;
constexpr std::uint32_t kCr3TxftcfgShift = 29;
constexpr std::uint32_t kFifoHalf = 0b010u;
constexpr std::uint32_t kFifoThreeQuarters = 0b011u;
constexpr std::uintptr_t kUsartBrr = 0x0C;
constexpr std::uintptr_t kUsartRtor = 0x14;  // RTO: bit times of silence after a stop bit
constexpr std::uintptr_t kUsartIsr = 0x1C;
constexpr std::uint32_t kIsrPe = 1u << 0;
constexpr std::uint32_t kIsrFe = 1u << 1;
constexpr std::uint32_t kIsrNe = 1u << 2;
constexpr std::uint32_t kIsrOre = 1u << 3;
constexpr std::uint32_t kIsrRxfne = 1u << 5;
constexpr std::uint32_t kIsrTc = 1u << 6;
constexpr std::uint32_t kIsrTxfnf = 1u << 7;
constexpr std::uint32_t kIsrRtof = 1u << 11;
constexpr std::uint32_t kIsrTeack = 1u << 21;
constexpr std::uint32_t kIsrReack = 1u << 22;
constexpr std::uintptr_t kUsartIcr = 0x20;  // PECF, FECF, NECF, ORECF, RTOCF at the ISR flags' bits
constexpr std::uintptr_t kUsartRdr = 0x24;
constexpr std::uintptr_t kUsartTdr = 0x28;
constexpr std::uintptr_t kUsartPresc = 0x2C;

// IWDG1 (RM0433, IWDG registers), clocked by the LSI (32 kHz)
constexpr std::uintptr_t kIwdg1 = 0x58004800u;
constexpr std::uintptr_t kIwdgKr = kIwdg1 + 0x00;
constexpr std::uint32_t kIwdgKeyReload = 0xAAAAu;
constexpr std::uint32_t kIwdgKeyAccess = 0x5555u;
constexpr std::uint32_t kIwdgKeyStart = 0xCCCCu;
constexpr std::uintptr_t kIwdgPr = kIwdg1 + 0x04;   // divider 4 << PR
constexpr std::uintptr_t kIwdgRlr = kIwdg1 + 0x08;  // 12 bits
constexpr std::uintptr_t kIwdgSr = kIwdg1 + 0x0C;   // PVU, RVU, WVU: an update is in progress
constexpr std::uint32_t kLsiHz = 32'000;

}  // namespace wiper::board::stm32h743

#include "clocks.hpp"

#include "stm32h743_registers.hpp"

namespace wiper::board::stm32h743 {
namespace {

constexpr std::uint32_t kHsiHz = 64'000'000;
constexpr std::uint32_t kHseHz = 8'000'000;
// How long a ready flag is waited for, on the DWT cycle counter (sys_ck): 10 ms at the HSI's
// 64 MHz, where every wait but the switch's runs; the oscillators and the regulator need well
// under 5 ms (a count of polls instead waited about half a second: its cycles per poll depend on
// the flash's reset wait states).
constexpr std::uint32_t kReadyTimeoutCycles = 640'000;

// PLL1 takes an 8 MHz reference (HSE / 1 or HSI / 8) into its wide-range VCO (960 or 800 MHz),
// which P halves to sys_ck. Q and R (VCO / 4, VCO / 2) are for peripherals' kernel clocks.
constexpr std::uint32_t kPllReferenceHz = 8'000'000;
constexpr std::uint32_t kDivP = 2;
constexpr std::uint32_t kDivQ = 4;
constexpr std::uint32_t kDivR = 2;

struct Plan {
  std::uint32_t core_hz;
  bool overdrive;         // VOS0: VOS1 plus the LDO's overdrive (revision V only)
  std::uint32_t latency;  // flash wait states for HCLK = core / 2
};
// RM0433's table of flash wait states: VOS0 up to 240 MHz HCLK needs 4, VOS1 at 200 MHz needs
// 2; both with WRHIGHFREQ = 2.
constexpr Plan kRevisionV{480'000'000, true, 4};
constexpr Plan kOlderRevisions{400'000'000, false, 2};
constexpr std::uint32_t kWrHighFreq = 2;

[[nodiscard]] bool wait_for(std::uintptr_t address, std::uint32_t mask, std::uint32_t value) {
  const std::uint32_t start = reg(kDwtCyccnt);
  while (reg(kDwtCyccnt) - start < kReadyTimeoutCycles) {
    if ((reg(address) & mask) == value) {
      return true;
    }
  }
  return (reg(address) & mask) == value;
}

void modify(std::uintptr_t address, std::uint32_t clear, std::uint32_t set) {
  reg(address) = (reg(address) & ~clear) | set;
}

// The supply configuration can be written once per power-up: LDO on, bypass off, then lock.
bool select_ldo_supply() {
  if ((reg(kPwrCr3) & kCr3Scuen) != 0) {
    modify(kPwrCr3, kCr3Scuen | kCr3Ldoen | kCr3Bypass, kCr3Ldoen);
    read_back(kPwrCr3);
  }
  return wait_for(kPwrCsr1, kCsr1Actvosrdy, kCsr1Actvosrdy);
}

// Each write is read back before VOSRDY is polled: until the write has reached the PWR block,
// VOSRDY still reads the old scale's 1 (RM0433, PWR_D3CR; ST's HAL reads it back the same way).
bool raise_core_voltage(bool overdrive) {
  modify(kPwrD3cr, kD3crVosMask, kD3crVosScale1);
  read_back(kPwrD3cr);
  if (!wait_for(kPwrD3cr, kD3crVosrdy, kD3crVosrdy)) {
    return false;
  }
  if (overdrive) {
    reg(kRccApb4enr) = reg(kRccApb4enr) | kApb4enrSyscfgen;
    read_back(kRccApb4enr);
    reg(kSyscfgPwrcr) = reg(kSyscfgPwrcr) | kPwrcrOden;
    read_back(kSyscfgPwrcr);
    return wait_for(kPwrD3cr, kD3crVosrdy, kD3crVosrdy);
  }
  return true;
}

// Back to the reset state's clocks: the HSI as sys_ck, every divider 1, PLL1 off. The flash
// keeps its wait states (more than 64 MHz needs).
Clocks on_hsi(const char* fault) {
  modify(kRccCfgr, kCfgrSwMask, kCfgrSwHsi);
  const bool switched = wait_for(kRccCfgr, kCfgrSwsMask, kCfgrSwsHsi);
  modify(kRccD1cfgr, kD1cfgrD1cpreMask | kD1cfgrHpreMask | kD1cfgrD1ppreMask, 0);
  modify(kRccD2cfgr, kD2cfgrD2ppre1Mask | kD2cfgrD2ppre2Mask, 0);
  modify(kRccD3cfgr, kD3cfgrD3ppreMask, 0);
  if (switched) {
    modify(kRccCr, kCrPll1on, 0);  // PLL1 cannot be turned off while it is sys_ck
  }
  return {ClockSource::hsi, kHsiHz, kHsiHz, kHsiHz, fault};
}

bool start_hse_bypass() {
  reg(kRccCr) = reg(kRccCr) | kCrHsebyp;  // HSEBYP only changes while the HSE is off
  reg(kRccCr) = reg(kRccCr) | kCrHseon;
  if (wait_for(kRccCr, kCrHserdy, kCrHserdy)) {
    return true;
  }
  modify(kRccCr, kCrHseon, 0);
  modify(kRccCr, kCrHsebyp, 0);
  return false;
}

bool start_pll1(bool from_hse, std::uint32_t core_hz) {
  const std::uint32_t source = from_hse ? kPllckselrPllsrcHse : kPllckselrPllsrcHsi;
  const std::uint32_t divm = (from_hse ? kHseHz : kHsiHz) / kPllReferenceHz;
  modify(kRccPllckselr, kPllckselrPllsrcMask | kPllckselrDivm1Mask,
         source | (divm << kPllckselrDivm1Shift));
  modify(kRccPllcfgr, kPllcfgrPll1fracen | kPllcfgrPll1vcosel | kPllcfgrPll1rgeMask,
         kPllcfgrPll1rge8To16Mhz | kPllcfgrDivp1en | kPllcfgrDivq1en | kPllcfgrDivr1en);
  const std::uint32_t divn = core_hz * kDivP / kPllReferenceHz;
  reg(kRccPll1divr) = ((divn - 1u) << kPll1divrN1Shift) | ((kDivP - 1u) << kPll1divrP1Shift) |
                      ((kDivQ - 1u) << kPll1divrQ1Shift) | ((kDivR - 1u) << kPll1divrR1Shift);
  reg(kRccCr) = reg(kRccCr) | kCrPll1on;
  return wait_for(kRccCr, kCrPll1rdy, kCrPll1rdy);
}

}  // namespace

Clocks start_clocks() {
  enable_cycle_counter();  // the ready flags' timeout
  // Revision V (REV_ID 0x2003) brought VOS0 and 480 MHz; a later REV_ID is taken to keep them
  // (matched with ==, later silicon ran at 400 MHz, a sixth of the tick's headroom lost).
  const bool revision_v = (reg(kDbgmcuIdc) >> kIdcRevIdShift) >= kRevIdV;
  const Plan& plan = revision_v ? kRevisionV : kOlderRevisions;

  if (!select_ldo_supply()) {
    return on_hsi("the LDO supply (PWR_CSR1.ACTVOSRDY)");
  }
  if (!raise_core_voltage(plan.overdrive)) {
    return on_hsi(plan.overdrive ? "VOS0 (PWR_D3CR.VOSRDY)" : "VOS1 (PWR_D3CR.VOSRDY)");
  }
  const bool hse = start_hse_bypass();
  if (!start_pll1(hse, plan.core_hz)) {
    return on_hsi("PLL1's lock (RCC_CR.PLL1RDY)");
  }

  // Dividers first (while still on the HSI), then the wait states, then the switch: the flash
  // must never see a faster HCLK than its wait states allow.
  modify(kRccD1cfgr, kD1cfgrD1cpreMask | kD1cfgrHpreMask | kD1cfgrD1ppreMask,
         kD1cfgrHpreDiv2 | kD1cfgrD1ppreDiv2);
  modify(kRccD2cfgr, kD2cfgrD2ppre1Mask | kD2cfgrD2ppre2Mask,
         kD2cfgrD2ppre1Div2 | kD2cfgrD2ppre2Div2);
  modify(kRccD3cfgr, kD3cfgrD3ppreMask, kD3cfgrD3ppreDiv2);
  const std::uint32_t acr = plan.latency | (kWrHighFreq << kAcrWrhighfreqShift);
  modify(kFlashAcr, kAcrLatencyMask | kAcrWrhighfreqMask, acr);
  if (!wait_for(kFlashAcr, kAcrLatencyMask | kAcrWrhighfreqMask, acr)) {
    return on_hsi("the flash wait states (FLASH_ACR)");
  }
  modify(kRccCfgr, kCfgrSwMask, kCfgrSwPll1);
  if (!wait_for(kRccCfgr, kCfgrSwsMask, kCfgrSwsPll1)) {
    return on_hsi("the switch to PLL1 (RCC_CFGR.SWS)");
  }

  const std::uint32_t apb_hz = plan.core_hz / 4u;
  return {hse ? ClockSource::pll_from_hse : ClockSource::pll_from_hsi, plan.core_hz, apb_hz,
          apb_hz};
}

}  // namespace wiper::board::stm32h743

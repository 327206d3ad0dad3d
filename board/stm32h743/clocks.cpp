#include "clocks.hpp"

#include "stm32h743_registers.hpp"

namespace wiper::board::stm32h743 {
namespace {

constexpr std::uint32_t kHsiHz = 64'000'000;
constexpr std::uint32_t kHseHz = 8'000'000;
// Polls for a ready flag before giving up. Each poll is a few cycles at 64 MHz, so this waits
// tens of milliseconds; the oscillators and the regulator need well under 5 ms.
constexpr std::uint32_t kReadyPolls = 1'000'000;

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

bool wait_for(std::uintptr_t address, std::uint32_t mask, std::uint32_t value) {
  for (std::uint32_t poll = 0; poll < kReadyPolls; ++poll) {
    if ((reg(address) & mask) == value) {
      return true;
    }
  }
  return false;
}

void modify(std::uintptr_t address, std::uint32_t clear, std::uint32_t set) {
  reg(address) = (reg(address) & ~clear) | set;
}

// The supply configuration can be written once per power-up: LDO on, bypass off, then lock.
void select_ldo_supply() {
  if ((reg(kPwrCr3) & kCr3Scuen) != 0) {
    modify(kPwrCr3, kCr3Scuen | kCr3Ldoen | kCr3Bypass, kCr3Ldoen);
  }
  wait_for(kPwrCsr1, kCsr1Actvosrdy, kCsr1Actvosrdy);
}

void raise_core_voltage(bool overdrive) {
  modify(kPwrD3cr, kD3crVosMask, kD3crVosScale1);
  wait_for(kPwrD3cr, kD3crVosrdy, kD3crVosrdy);
  if (overdrive) {
    reg(kRccApb4enr) = reg(kRccApb4enr) | kApb4enrSyscfgen;
    read_back(kRccApb4enr);
    reg(kSyscfgPwrcr) = reg(kSyscfgPwrcr) | kPwrcrOden;
    wait_for(kPwrD3cr, kD3crVosrdy, kD3crVosrdy);
  }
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
  const bool revision_v = (reg(kDbgmcuIdc) >> kIdcRevIdShift) == kRevIdV;
  const Plan& plan = revision_v ? kRevisionV : kOlderRevisions;

  select_ldo_supply();
  raise_core_voltage(plan.overdrive);
  const bool hse = start_hse_bypass();
  if (!start_pll1(hse, plan.core_hz)) {
    modify(kRccCr, kCrPll1on, 0);
    return {ClockSource::hsi, kHsiHz, kHsiHz, kHsiHz};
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
  wait_for(kFlashAcr, kAcrLatencyMask | kAcrWrhighfreqMask, acr);
  modify(kRccCfgr, kCfgrSwMask, kCfgrSwPll1);
  if (!wait_for(kRccCfgr, kCfgrSwsMask, kCfgrSwsPll1)) {
    return {ClockSource::hsi, kHsiHz, kHsiHz / 4u, kHsiHz / 4u};  // the dividers are set
  }

  const std::uint32_t apb_hz = plan.core_hz / 4u;
  return {hse ? ClockSource::pll_from_hse : ClockSource::pll_from_hsi, plan.core_hz, apb_hz,
          apb_hz};
}

}  // namespace wiper::board::stm32h743

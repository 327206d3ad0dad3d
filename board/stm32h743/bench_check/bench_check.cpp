// The bench self-test of the stm32h743 (issue 21; scripts/bench-check flashes it and reads its
// console). Each check prints one line, PASS or FAIL, with what it measured:
//   - the chip and its power and clock state as the board left them (DBGMCU_IDC, PWR_CR3,
//     ACTVOS, ODEN, RCC_CFGR.SWS, FLASH_ACR), and sys_ck / 10 put out on MCO2 (PC9) for a probe;
//   - the joint bus in loopback (a wire from PB6 to PB7): a full cycle's bytes every tick for
//     a second, with the bytes lost, the bus's interrupts a cycle and the worst tick;
//   - flash bank 2: erase, program, read back, and a torn word (programmed twice) that must
//     read as no record while its neighbour reads whole. It erases the bank's last sector, the
//     second slot of the board's settings record;
//   - the watchdog: the feeding stops, the board must reset, and the next boot reports IWDG1 as
//     the reset's cause (that boot runs the other checks again and then halts).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "board/board.hpp"
#include "hal/console_stream.hpp"
#include "stm32h743_board.hpp"
#include "stm32h743_registers.hpp"

namespace {

using namespace wiper;
using namespace wiper::board::stm32h743;

constexpr std::uint32_t kDevIdStm32h743 = 0x450;  // DEV_ID of the STM32H742/743/753/750
constexpr std::uint32_t kMco2Divider = 10;
constexpr std::uint32_t kAlternateFunctionMco = 0;  // AF0 on PC9
// A cycle's traffic on the bus: the 166-byte command frame out (the larger direction), which
// the loopback wire brings back.
constexpr std::size_t kCycleBytes = 166;
constexpr std::uint32_t kLoopbackCycles = 1000;
// Per cycle: about 14 transmit refills (12 places each) and 21 receive thresholds (8 bytes),
// plus the receiver timeout; one interrupt a byte would be 332.
constexpr std::uint32_t kInterruptsPerCycleLimit = 48;
constexpr std::uint32_t kTickWorkLimitUs = 200;
constexpr std::size_t kFlashSectorOffset = 7 * kFlashSectorBytes;
constexpr std::uint32_t kWatchdogWaitMs = 100;

std::uint32_t g_passed = 0;
std::uint32_t g_failed = 0;

hal::ConsoleStream line(bool passed, const char* name) {
  (passed ? g_passed : g_failed) += 1;
  hal::ConsoleStream out(board::console());
  out << (passed ? "PASS " : "FAIL ") << name << ": ";
  return out;
}

std::uint32_t bits(std::uint32_t value, std::uint32_t shift, std::uint32_t mask) {
  return (value >> shift) & mask;
}

void check_chip() {
  const std::uint32_t idc = reg(kDbgmcuIdc);
  const std::uint32_t rev_id = idc >> kIdcRevIdShift;
  line((idc & 0xFFFu) == kDevIdStm32h743, "DBGMCU_IDC")
      << hal::Hex{idc} << " (DEV_ID " << hal::Hex{idc & 0xFFFu} << ", REV_ID " << hal::Hex{rev_id}
      << ")\n";

  const std::uint32_t cr3 = reg(kPwrCr3);
  line((cr3 & (kCr3Ldoen | kCr3Bypass)) == kCr3Ldoen, "PWR_CR3")
      << hal::Hex{cr3} << " (the LDO supplies the core)\n";

  const std::uint32_t csr1 = reg(kPwrCsr1);
  const std::uint32_t actvos = bits(csr1, kCsr1ActvosShift, 0x3u);
  line(actvos == 3u && (csr1 & kCsr1Actvosrdy) != 0, "ACTVOS")
      << actvos << " (3: VOS1, or VOS0 with ODEN), PWR_CSR1 " << hal::Hex{csr1} << '\n';

  const bool overdrive = (reg(kSyscfgPwrcr) & kPwrcrOden) != 0;
  const bool wants_overdrive = rev_id >= kRevIdV;
  line(overdrive == wants_overdrive, "ODEN")
      << (overdrive ? 1 : 0)
      << (wants_overdrive ? " (revision V: VOS0, 480 MHz)\n"
                          : " (before revision V: VOS1, 400 MHz)\n");

  const Clocks& clocks = running_clocks();
  const std::uint32_t cfgr = reg(kRccCfgr);
  line((cfgr & kCfgrSwsMask) == kCfgrSwsPll1 && clocks.fault == nullptr, "RCC_CFGR.SWS")
      << bits(cfgr, 3, 0x7u) << " (3: PLL1), sys_ck " << clocks.core_hz << " Hz"
      << (clocks.fault != nullptr ? ", clock fault: " : "")
      << (clocks.fault != nullptr ? clocks.fault : "") << '\n';

  // RM0433's wait states: 4 for the 240 MHz AXI clock at VOS0, 2 for 200 MHz at VOS1.
  const std::uint32_t acr = reg(kFlashAcr);
  const std::uint32_t latency = acr & kAcrLatencyMask;
  const std::uint32_t wrhighfreq = bits(acr, kAcrWrhighfreqShift, 0x3u);
  const std::uint32_t wanted_latency = clocks.core_hz == 480'000'000u ? 4u : 2u;
  line(latency == wanted_latency && wrhighfreq == 2u, "FLASH_ACR")
      << hal::Hex{acr} << " (LATENCY " << latency << ", WRHIGHFREQ " << wrhighfreq << ")\n";
}

void put_clock_on_mco2() {
  enable_clock(kRccAhb4enr, kAhb4enrGpiocen);
  reg(kRccCfgr) = (reg(kRccCfgr) & ~(kCfgrMco2Mask | kCfgrMco2preMask)) |
                  (kMco2Divider << kCfgrMco2preShift);  // source 0: sys_ck
  route_pin(kGpioC, 9, kAlternateFunctionMco);
  const std::uint32_t cfgr = reg(kRccCfgr);
  line(bits(cfgr, kCfgrMco2preShift, 0xFu) == kMco2Divider && (cfgr & kCfgrMco2Mask) == 0, "MCO2")
      << "sys_ck / " << kMco2Divider << " on PC9: a probe must read "
      << running_clocks().core_hz / kMco2Divider << " Hz\n";
}

// The bus loopback, run by the tick: each tick takes what came back, checks it against what
// was sent, and sends the next cycle's bytes.
struct Loopback {
  std::uint32_t cycles = 0;
  std::uint32_t sent = 0;
  std::uint32_t received = 0;
  std::uint32_t mismatched = 0;
  std::uint32_t worst_tick_cycles = 0;
  std::uint8_t next_sent = 0;
  std::uint8_t next_received = 0;
};
Loopback g_loopback;

void take_back() {
  std::array<std::byte, 64> buffer{};
  while (true) {
    const std::size_t n = board::serial().read(buffer);
    if (n == 0) {
      return;
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (static_cast<std::uint8_t>(buffer[k]) != g_loopback.next_received) {
        ++g_loopback.mismatched;
      }
      g_loopback.next_received = static_cast<std::uint8_t>(g_loopback.next_received + 1u);
    }
    g_loopback.received += static_cast<std::uint32_t>(n);
  }
}

void loopback_tick(bool /*previous_overran*/) {
  const std::uint32_t start = board::cycle_count();
  take_back();
  if (g_loopback.cycles < kLoopbackCycles) {
    std::array<std::byte, kCycleBytes> frame{};
    for (std::byte& b : frame) {
      b = static_cast<std::byte>(g_loopback.next_sent);
      g_loopback.next_sent = static_cast<std::uint8_t>(g_loopback.next_sent + 1u);
    }
    g_loopback.sent += static_cast<std::uint32_t>(board::serial().write(frame));
    ++g_loopback.cycles;
  }
  const std::uint32_t work = board::cycle_count() - start;
  g_loopback.worst_tick_cycles =
      work > g_loopback.worst_tick_cycles ? work : g_loopback.worst_tick_cycles;
}

void check_bus_loopback() {
  const Usart& bus = bus_usart();
  const std::uint32_t interrupts_before = bus.interrupts();
  const std::uint32_t lost_before = bus.rx_lost();
  const std::uint32_t errors_before = bus.rx_errors();
  (void)board::set_tick_handler(&loopback_tick);
  const std::uint32_t start = board::ticks().now();
  while (board::ticks().now() - start < kLoopbackCycles + 5u) {
    board::wait_for_interrupt();  // the last cycle's bytes come back within the 5 ticks
  }
  (void)board::set_tick_handler(nullptr);
  take_back();
  const std::uint32_t lost = g_loopback.sent - g_loopback.received;
  const std::uint32_t interrupts = bus.interrupts() - interrupts_before;
  const std::uint32_t per_cycle = (interrupts + kLoopbackCycles - 1) / kLoopbackCycles;
  const std::uint32_t worst_us =
      g_loopback.worst_tick_cycles / (running_clocks().core_hz / 1'000'000u);
  const std::uint32_t overruns = bus.rx_lost() - lost_before;
  const std::uint32_t errors = bus.rx_errors() - errors_before;
  const bool whole = g_loopback.sent == kLoopbackCycles * kCycleBytes && lost == 0 &&
                     g_loopback.mismatched == 0 && overruns == 0 && errors == 0;
  line(whole, "bus loopback") << g_loopback.sent << " bytes sent, " << lost << " lost, "
                              << g_loopback.mismatched << " wrong, " << overruns << " overrun, "
                              << errors << " framing errors (wire PB6 to PB7)\n";
  line(per_cycle <= kInterruptsPerCycleLimit, "bus interrupts")
      << per_cycle << " a cycle (limit " << kInterruptsPerCycleLimit << ")\n";
  line(worst_us <= kTickWorkLimitUs, "worst tick")
      << worst_us << " us of " << kTickWorkLimitUs << " (the tick's own work, interrupts in it)\n";
}

void check_flash() {
  FlashBank2& flash = flash_bank2();
  const std::uint32_t start = board::cycle_count();
  const Status erased = flash.erase_sector(kFlashSectorOffset);
  const std::uint32_t erase_ms =
      (board::cycle_count() - start) / (running_clocks().core_hz / 1000u);
  std::array<std::byte, 2 * kFlashWordBytes> written{};
  for (std::size_t k = 0; k < written.size(); ++k) {
    written[k] = static_cast<std::byte>(k * 7u + 3u);
  }
  const Status programmed =
      erased == Status::ok ? flash.program(kFlashSectorOffset, written) : erased;
  std::array<std::byte, 2 * kFlashWordBytes> read{};
  const Status read_status =
      programmed == Status::ok ? flash.read(kFlashSectorOffset, read) : programmed;
  line(read_status == Status::ok && std::ranges::equal(read, written), "flash round trip")
      << "erase " << erase_ms << " ms, program and read of " << written.size()
      << " bytes: " << to_string(read_status) << '\n';

  // A word programmed twice, with different bits, fails its ECC as a power cut's half-written
  // word does; the word before it stays whole.
  const std::size_t torn = kFlashSectorOffset + written.size();
  std::array<std::uint32_t, 8> first{};
  first.fill(0x5555AAAAu);
  std::array<std::uint32_t, 8> second{};
  second.fill(0x0F0F0F0Fu);
  const Status first_status = flash.program_over(torn, first);
  const Status second_status = flash.program_over(torn, second);
  std::array<std::byte, kFlashWordBytes> torn_word{};
  const Status torn_read = flash.read(torn, torn_word);
  std::array<std::byte, kFlashWordBytes> neighbour{};
  const Status neighbour_read = flash.read(kFlashSectorOffset + kFlashWordBytes, neighbour);
  const bool passed = first_status == Status::ok && second_status == Status::ok &&
                      torn_read == Status::no_record && neighbour_read == Status::ok &&
                      std::ranges::equal(neighbour, std::span(written).subspan(kFlashWordBytes));
  line(passed, "torn word") << "programs " << to_string(first_status) << ", "
                            << to_string(second_status) << "; its read " << to_string(torn_read)
                            << " (no_record wanted), its neighbour's " << to_string(neighbour_read)
                            << '\n';
  (void)flash.erase_sector(
      kFlashSectorOffset);  // leave the sector erased, as a settings slot expects
}

// The reset causes of this boot, which are then cleared for the next one.
std::uint32_t take_reset_causes() {
  const std::uint32_t causes = reg(kRccRsr);
  reg(kRccRsr) = causes | kRsrRmvf;
  return causes;
}

[[noreturn]] void stop_feeding_the_watchdog() {
  hal::ConsoleStream(board::console())
      << "watchdog: started, and now no longer fed: the board must reset within 50 ms\n";
  board::console().flush();
  board::kick_watchdog();  // starts IWDG1
  const std::uint32_t start = board::cycle_count();
  const std::uint32_t limit = kWatchdogWaitMs * (running_clocks().core_hz / 1000u);
  while (board::cycle_count() - start < limit) {
  }
  line(false, "watchdog") << "no reset " << kWatchdogWaitMs << " ms after the feeding stopped\n";
  board::exit(1);
}

}  // namespace

int main() {
  const std::uint32_t reset_causes = take_reset_causes();
  const bool after_watchdog = (reset_causes & kRsrIwdg1rstf) != 0;
  board::init();
  hal::ConsoleStream(board::console())
      << "\nbench check on " << board::info().name << ", reset causes RCC_RSR "
      << hal::Hex{reset_causes} << '\n';
  check_chip();
  put_clock_on_mco2();
  check_bus_loopback();
  check_flash();
  if (!after_watchdog) {
    stop_feeding_the_watchdog();
  }
  line(true, "watchdog") << "this boot followed IWDG1's reset (RCC_RSR " << hal::Hex{reset_causes}
                         << ", IWDG1RSTF set)\n";
  hal::ConsoleStream(board::console())
      << "bench check complete: " << g_passed << " passed, " << g_failed << " failed\n";
  return g_failed == 0 ? 0 : 1;
}

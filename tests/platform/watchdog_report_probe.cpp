// A fatal report that takes longer than the watchdog's timeout must still arrive whole: the
// console feeds a started watchdog while a fatal report drains (cortex_m::begin_fatal_report).
// The probe starts the board's watchdog, shortens its count far below the report's length (the
// MPS2's CMSDK watchdog: 250 counts of 25 MHz, 10 µs; the report is ~60 µs of the emulated
// core's time under -icount shift=0), and fails an assertion whose text is 48 lines. Unfed, the
// watchdog's interrupt (the NMI) cuts the report after a few lines, "unexpected exception 2".

#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/core/assert.hpp"
#include "board/board.hpp"
#include "cmsdk_watchdog.hpp"

namespace {

// The CMSDK APB watchdog of every MPS2 board (QEMU hw/arm/mps2.c; board/mps2/board_config.hpp).
constexpr std::uintptr_t kWatchdogBase = 0x40008000u;
constexpr int kLines = 48;
constexpr std::uint32_t kShortLoadCounts = 250;

// "report line NN of 48 ...\n" × 48, at compile time: nothing runs between the watchdog's new
// count and the report.
constexpr auto kReport = [] {
  constexpr char kHead[] = "report line ";
  constexpr char kTail[] = " of 48: the watchdog must not cut this report short";
  std::array<char, kLines * 80 + 1> text{};
  std::size_t at = 0;
  for (int line = 1; line <= kLines; ++line) {
    for (const char c : kHead) {
      if (c != '\0')
        text[at++] = c;
    }
    text[at++] = static_cast<char>('0' + line / 10);
    text[at++] = static_cast<char>('0' + line % 10);
    for (const char c : kTail) {
      if (c != '\0')
        text[at++] = c;
    }
    text[at++] = '\n';
  }
  text[at] = '\0';
  return text;
}();

}  // namespace

int main() {
  wiper::board::init();
  wiper::board::kick_watchdog();  // started by the board, as the firmware's tick does
  // A second driver on the same watchdog starts it again: its LOAD write restarts the count
  // from the short one, which the board's kicks then reload.
  wiper::board::CmsdkWatchdog(kWatchdogBase).kick(kShortLoadCounts);
  wiper::assertion_failed(kReport.data(), __FILE__, __LINE__);
}

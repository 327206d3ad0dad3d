#include "systick.hpp"

#include "cortex_m_registers.hpp"

namespace {
// Written only by the SysTick exception; a 32-bit aligned read is atomic on ARMv7-M.
volatile std::uint32_t g_tick_count = 0;
// The application's control tick, run in the SysTick exception (set before it matters), and
// whether its last run overran: the next SysTick came due before it returned.
void (*volatile g_tick_handler)(bool) = nullptr;
bool g_overran = false;
}  // namespace

extern "C" void SysTick_Handler() {
  g_tick_count = g_tick_count + 1u;
  if (auto* handler = g_tick_handler) {
    handler(g_overran);
    g_overran = (wiper::board::cortex_m::reg(wiper::board::cortex_m::kScbIcsr) &
                 wiper::board::cortex_m::kIcsrPendStSet) != 0;
  }
}

namespace wiper::board {

void set_systick_handler(void (*handler)(bool previous_overran)) {
  g_tick_handler = handler;
}

}  // namespace wiper::board

namespace wiper::board {

bool SysTickSource::start(std::uint32_t core_hz, std::uint32_t rate_hz) {
  if (rate_hz == 0 || core_hz % rate_hz != 0) {
    return false;
  }
  const std::uint32_t reload = core_hz / rate_hz - 1u;
  if (reload == 0 || reload > cortex_m::kSystRvrMax) {
    return false;
  }
  using namespace cortex_m;
  reg(kSystCsr) = 0;
  reg(kSystRvr) = reload;
  reg(kSystCvr) = 0;
  reg(kSystCsr) = kSystCsrEnable | kSystCsrTickInt | kSystCsrClkSourceCore;
  rate_hz_ = rate_hz;
  return true;
}

std::uint32_t SysTickSource::do_now() const {
  return g_tick_count;
}

std::uint32_t SysTickSource::do_wait_next() {
  if (rate_hz_ == 0) {
    return g_tick_count;  // not started: there is no tick to wait for
  }
  const std::uint32_t start = g_tick_count;
  while (g_tick_count == start) {
    asm volatile("wfi");
  }
  return g_tick_count;
}

}  // namespace wiper::board

#include "deferred.hpp"

#include "cortex_m_registers.hpp"

namespace {
void (*volatile g_deferred_handler)() = nullptr;
constexpr std::uint32_t kIcsrPendSvSet = 1u << 28;
}  // namespace

extern "C" void PendSV_Handler() {
  if (auto* handler = g_deferred_handler) {
    handler();
  }
}

namespace wiper::board {

void set_pendsv_handler(void (*handler)()) {
  using namespace cortex_m;
  // PendSV at the lowest priority (SHPR3 bits 23:16): below SysTick and every interrupt.
  reg(kScbShpr3) = (reg(kScbShpr3) & 0xFF00FFFFu) | (0xFFu << 16);
  g_deferred_handler = handler;
}

void request_pendsv() {
  cortex_m::reg(cortex_m::kScbIcsr) = kIcsrPendSvSet;
}

}  // namespace wiper::board

// Reset and the vector table of the STM32H743: the core's exceptions and the 150 interrupt
// lines, of which USART1 (the bus) and USART3 (the command port) are used.

#include <array>
#include <cstddef>
#include <cstdint>

#include "cortex_m_registers.hpp"
#include "memory_protection.hpp"
#include "startup.hpp"
#include "stm32h743_registers.hpp"

// Symbols from board/cortex-m/sections.ld and this board's memory.ld.
extern "C" {
extern std::uint32_t __stack_start;
extern std::uint32_t __stack_end;
extern std::uint32_t _sidata;
extern std::uint32_t _sdata;
extern std::uint32_t _edata;
extern std::uint32_t _sbss;
extern std::uint32_t _ebss;
extern std::uint32_t _sbss_axi;
extern std::uint32_t _ebss_axi;
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[];
extern InitFunction __preinit_array_end[];
extern InitFunction __init_array_start[];
extern InitFunction __init_array_end[];
void USART1_IRQHandler();  // stm32h743_board.cpp
void USART3_IRQHandler();
}

// Calling ::main from C++ is ill-formed; bind to the symbol instead.
extern "C" int wiper_application_main() asm("main");

namespace {

using namespace wiper::board::stm32h743;

std::uint32_t* current_stack_pointer() {
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

void barrier() {
  asm volatile("dsb\n\tisb" ::: "memory");
}

// PM0253 "Initializing and enabling the L1 cache": invalidate, then enable. The caches hold
// flash and AXI SRAM lines; the DTCM (stack, statics) bypasses them.
void enable_caches() {
  barrier();
  reg(kScbIciallu) = 0;
  barrier();
  reg(kScbCsselr) = 0;  // level 1 data cache
  barrier();
  const std::uint32_t ccsidr = reg(kScbCcsidr);
  const std::uint32_t sets = ((ccsidr >> 13) & 0x7FFFu) + 1u;
  const std::uint32_t ways = ((ccsidr >> 3) & 0x3FFu) + 1u;
  for (std::uint32_t set = 0; set < sets; ++set) {
    for (std::uint32_t way = 0; way < ways; ++way) {
      reg(kScbDcisw) = (way << 30) | (set << 5);  // 4 ways, 32-byte lines on the M7
    }
  }
  barrier();
  reg(kScbCcr) = reg(kScbCcr) | kCcrIc | kCcrDc;
  barrier();
}

void zero(std::uint32_t* begin, const std::uint32_t* end) {
  for (std::uint32_t* word = begin; word < end;) {
    *word++ = 0u;
  }
}

}  // namespace

extern "C" [[noreturn]] void Reset_Handler();

namespace {

using Handler = void (*)();

struct VectorTable {
  const void* initial_stack_pointer;
  Handler core[15];
  std::array<Handler, kIrqCount> external;
};

constexpr std::array<Handler, kIrqCount> external_handlers() {
  std::array<Handler, kIrqCount> handlers{};
  for (Handler& handler : handlers) {
    handler = Default_Handler;
  }
  handlers[kIrqUsart1] = USART1_IRQHandler;
  handlers[kIrqUsart3] = USART3_IRQHandler;
  return handlers;
}

}  // namespace

// ARMv7-M B1.5.3: word 0 is the initial SP, then Reset, NMI, HardFault, MemManage, BusFault,
// UsageFault, four reserved, SVCall, DebugMonitor, reserved, PendSV, SysTick, then the IRQs.
// 166 words: VTOR wants it on a 1 KiB boundary, which the start of flash is.
extern "C" __attribute__((section(".isr_vector"), used)) const VectorTable wiper_vector_table = {
    &__stack_end,
    {Reset_Handler, Default_Handler, HardFault_Handler, Default_Handler, Default_Handler,
     Default_Handler, nullptr, nullptr, nullptr, nullptr, Default_Handler, Default_Handler, nullptr,
     PendSV_Handler, SysTick_Handler},
    external_handlers()};

extern "C" void Reset_Handler() {
  using namespace wiper::board;
  // The boot address option bytes can point elsewhere (the system bootloader hands over too).
  reg(kScbVtor) = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&wiper_vector_table));
  // The FPU must be on before the first floating-point instruction (else a NOCP UsageFault).
  reg(cortex_m::kScbCpacr) = reg(cortex_m::kScbCpacr) | cortex_m::kCpacrCp10Cp11Full;
  barrier();
  // ES0392, revision Y: reads from the AXI SRAM can return corrupted data; the workaround cuts
  // the AXI SRAM target's read issuing capability to 1 (ST's SystemInit does the same).
  // Before the first access to it (.bss_axi, when .bss spills there) and before the caches.
  if ((reg(kDbgmcuIdc) >> kIdcRevIdShift) < kRevIdFirstWithoutAxiErratum) {
    reg(kAxiTarg7FnMod) = reg(kAxiTarg7FnMod) | kFnModReadIssOverride;
    barrier();
  }
  // The MPU's memory map before the caches, so that no line is ever filled from memory it
  // makes uncached (init() reports a map that did not take).
  (void)protect_memory();
  enable_caches();
  // Paint the free stack below us so the high-water mark can be measured later.
  for (std::uint32_t* word = &__stack_start; word < current_stack_pointer() - 16; ++word) {
    *word = cortex_m::kStackPaint;
  }
  const std::uint32_t* source = &_sidata;
  for (std::uint32_t* word = &_sdata; word < &_edata;) {
    *word++ = *source++;
  }
  zero(&_sbss, &_ebss);
  zero(&_sbss_axi, &_ebss_axi);
  // Static constructors (newlib's __libc_init_array needs crti's _init: iterate ourselves).
  for (InitFunction* f = __preinit_array_start; f < __preinit_array_end; ++f) {
    (*f)();
  }
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  wiper::board::exit(wiper_application_main());
}

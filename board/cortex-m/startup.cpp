#include "startup.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

#include "cortex_m_registers.hpp"
#include "mpu.hpp"
#include "semihosting.hpp"

// Symbols from board/cortex-m/sections.ld.
extern "C" {
extern std::uint32_t __stack_start;
extern std::uint32_t __stack_end;
extern std::uint32_t _sidata;
extern std::uint32_t _sdata;
extern std::uint32_t _edata;
extern std::uint32_t _sbss;
extern std::uint32_t _ebss;
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[];
extern InitFunction __preinit_array_end[];
extern InitFunction __init_array_start[];
extern InitFunction __init_array_end[];
}

// Calling ::main from C++ is ill-formed; bind to the symbol instead.
extern "C" int wiper_application_main() asm("main");

namespace wiper::board::cortex_m {
namespace {

std::uint32_t* current_stack_pointer() {
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

}  // namespace

void fatal_exit(ExitCode code) {
  console().flush();
  semihosting::exit(static_cast<int>(code));
}

}  // namespace wiper::board::cortex_m

using namespace wiper::board;

extern "C" [[noreturn]] void Reset_Handler() {
  using namespace cortex_m;
#if defined(__ARM_FP)
  // The FPU must be on before the first floating-point instruction (else a NOCP UsageFault).
  reg(kScbCpacr) = reg(kScbCpacr) | kCpacrCp10Cp11Full;
  asm volatile("dsb\n\tisb" ::: "memory");
#endif
  // Paint the free stack below us so the high-water mark can be measured later.
  for (std::uint32_t* word = &__stack_start; word < current_stack_pointer() - 16; ++word) {
    *word = kStackPaint;
  }
  const std::uint32_t* source = &_sidata;
  for (std::uint32_t* word = &_sdata; word < &_edata;) {
    *word++ = *source++;
  }
  for (std::uint32_t* word = &_sbss; word < &_ebss;) {
    *word++ = 0u;
  }
  // From here a stack overflow is a reported HardFault; stack_usage() says if the guard is on.
  (void)mpu::enable_with_stack_guard();
  // Static constructors (newlib's __libc_init_array needs crti's _init: iterate ourselves).
  for (InitFunction* f = __preinit_array_start; f < __preinit_array_end; ++f) {
    (*f)();
  }
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  wiper::board::exit(wiper_application_main());
}

// A board that takes UART0's receive interrupt defines this; unexpected otherwise.
extern "C" __attribute__((weak)) void Uart0Rx_IRQHandler() {
  Default_Handler();
}

namespace {

using Handler = void (*)();
constexpr std::size_t kExternalInterrupts = 48;  // covers the MPS2 FPGA images' interrupt lines

struct VectorTable {
  const void* initial_stack_pointer;
  Handler core[15];
  std::array<Handler, kExternalInterrupts> external;
};

constexpr std::array<Handler, kExternalInterrupts> all_default_handlers() {
  std::array<Handler, kExternalInterrupts> handlers{};
  for (Handler& handler : handlers) {
    handler = Default_Handler;
  }
  handlers[0] = Uart0Rx_IRQHandler;  // the MPS2's UART0 receive line (QEMU hw/arm/mps2.c)
  return handlers;
}

}  // namespace

// ARMv7-M B1.5.3: word 0 is the initial SP, then Reset, NMI, HardFault, MemManage, BusFault,
// UsageFault, four reserved, SVCall, DebugMonitor, reserved, PendSV, SysTick, then the IRQs.
extern "C" __attribute__((section(".isr_vector"), used)) const VectorTable wiper_vector_table = {
    &__stack_end,
    {Reset_Handler, Default_Handler, HardFault_Handler, Default_Handler, Default_Handler,
     Default_Handler, nullptr, nullptr, nullptr, nullptr, Default_Handler, Default_Handler, nullptr,
     PendSV_Handler, SysTick_Handler},
    all_default_handlers()};

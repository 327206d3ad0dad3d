// Fault reporting and the stack watermark, common to every Cortex-M board: they need only the
// board's console() and its fatal_exit() (which ends the program its own way: semihosting in
// QEMU, a halt on hardware).

#include <cstdint>

#include "cortex_m_registers.hpp"
#include "hal/console_stream.hpp"
#include "mpu.hpp"
#include "startup.hpp"

// Symbols from board/cortex-m/sections.ld.
extern "C" {
extern std::uint32_t __stack_start;
extern std::uint32_t __stack_end;
}

namespace wiper::board::cortex_m {
namespace {

void print_register(hal::ConsoleStream& out, const char* name, std::uint32_t value) {
  out << "  " << name << " = " << hal::Hex{value} << '\n';
}

}  // namespace

StackUsage stack_usage() {
  const std::uint32_t* word = &__stack_start;
  while (word < &__stack_end && *word == kStackPaint) {
    ++word;
  }
  const auto size = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_end) -
                                               reinterpret_cast<std::uintptr_t>(&__stack_start));
  const auto used = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_end) -
                                               reinterpret_cast<std::uintptr_t>(word));
  return {used, size, mpu::stack_guard_bytes()};
}

bool stack_overflowed() {
  return __stack_start != kStackPaint;
}

}  // namespace wiper::board::cortex_m

using namespace wiper::board;

// Called by HardFault_Handler on the fault stack, with a copy of the exception frame the core
// pushed (r0-r3, r12, lr, pc, xpsr) and the stack pointer the core pushed it at.
extern "C" [[noreturn]] __attribute__((used)) void wiper_report_hard_fault(
    const std::uint32_t* frame, std::uint32_t stack_pointer) {
  using namespace cortex_m;
  begin_fatal_report();
  console().flush();
  wiper::hal::ConsoleStream out(console());
  out << "\n*** HardFault\n";
  print_register(out, "CFSR ", reg(kScbCfsr));
  print_register(out, "HFSR ", reg(kScbHfsr));
  print_register(out, "MMFAR", reg(kScbMmfar));
  print_register(out, "BFAR ", reg(kScbBfar));
  // MMFSR.MSTKERR, BFSR.STKERR: the core's push of the frame faulted, so it holds nothing.
  if ((reg(kScbCfsr) & (kCfsrMstkerr | kCfsrStkerr)) == 0) {
    print_register(out, "PC   ", frame[6]);
    print_register(out, "LR   ", frame[5]);
    print_register(out, "xPSR ", frame[7]);
    print_register(out, "R0   ", frame[0]);
  } else {
    out << "  (no exception frame: its push faulted)\n";
  }
  print_register(out, "SP   ", stack_pointer);
  if (stack_pointer < reinterpret_cast<std::uintptr_t>(&__stack_start) || stack_overflowed()) {
    out << "  (the stack has overflowed)\n";
  }
  fatal_exit(ExitCode::hard_fault);
}

// Picks the stack the fault was taken on (EXC_RETURN bit 2), copies its frame into r4-r11 and
// moves to the fault stack (sections.ld), where the frame's copy goes first. After a stack
// overflow the stack pointer lies in the guard or below it, where the report could not run;
// the frame itself may lie where the fault stack's top is. Nothing here pushes before the
// move, and the handler never returns, so r4-r11 are free.
extern "C" __attribute__((naked)) void HardFault_Handler() {
  asm volatile(
      "tst lr, #4\n\t"
      "ite eq\n\t"
      "mrseq r1, msp\n\t"
      "mrsne r1, psp\n\t"
      "ldmia r1, {r4-r11}\n\t"
      "movw r0, #:lower16:__fault_stack_end\n\t"
      "movt r0, #:upper16:__fault_stack_end\n\t"
      "mov sp, r0\n\t"
      "push {r4-r11}\n\t"
      "mov r0, sp\n\t"
      "b wiper_report_hard_fault\n\t");
}

extern "C" void Default_Handler() {
  std::uint32_t ipsr;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  cortex_m::begin_fatal_report();
  console().flush();
  wiper::hal::ConsoleStream(console()) << "\n*** unexpected exception " << ipsr << '\n';
  cortex_m::fatal_exit(ExitCode::unexpected_interrupt);
}

#include "semihosting.hpp"

namespace wiper::board::semihosting {
namespace {

constexpr std::uintptr_t kSysWrite0 = 0x04;
constexpr std::uintptr_t kSysExitExtended = 0x20;
constexpr std::uintptr_t kAdpStoppedApplicationExit = 0x20026;

std::uintptr_t call(std::uintptr_t operation, const void* argument) {
  std::uintptr_t result;
  asm volatile(
      "mov r0, %1\n\t"
      "mov r1, %2\n\t"
      "bkpt #0xAB\n\t"
      "mov %0, r0"
      : "=r"(result)
      : "r"(operation), "r"(argument)
      : "r0", "r1", "memory");
  return result;
}

}  // namespace

void write0(const char* text) {
  call(kSysWrite0, text);
}

void exit(int status) {
  const std::uintptr_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uintptr_t>(status)};
  call(kSysExitExtended, block);
  for (;;) {
    asm volatile("wfi");
  }
}

}  // namespace wiper::board::semihosting

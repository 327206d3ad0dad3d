#include "semihosting.hpp"

namespace wiper::board::semihosting {
namespace {

constexpr std::uintptr_t kSysOpen = 0x01;
constexpr std::uintptr_t kSysWrite = 0x05;
constexpr std::uintptr_t kSysRead = 0x06;
constexpr std::uintptr_t kSysGetCmdline = 0x15;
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

int open(const char* path, int mode) {
  std::size_t length = 0;
  while (path[length] != '\0') {
    ++length;
  }
  const std::uintptr_t block[3] = {reinterpret_cast<std::uintptr_t>(path),
                                   static_cast<std::uintptr_t>(mode), length};
  return static_cast<int>(call(kSysOpen, block));
}

bool write(int handle, std::span<const std::byte> bytes) {
  const std::uintptr_t block[3] = {static_cast<std::uintptr_t>(handle),
                                   reinterpret_cast<std::uintptr_t>(bytes.data()), bytes.size()};
  return call(kSysWrite, block) == 0;  // the bytes not written
}

std::size_t read(int handle, std::span<std::byte> buffer) {
  const std::uintptr_t block[3] = {static_cast<std::uintptr_t>(handle),
                                   reinterpret_cast<std::uintptr_t>(buffer.data()), buffer.size()};
  const std::uintptr_t left = call(kSysRead, block);  // the bytes not read
  return left <= buffer.size() ? buffer.size() - left : 0;
}

bool command_line(std::span<char> out) {
  std::uintptr_t block[2] = {reinterpret_cast<std::uintptr_t>(out.data()), out.size()};
  return !out.empty() && call(kSysGetCmdline, block) == 0 && block[1] > 0;
}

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

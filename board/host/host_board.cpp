#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

#include "algo/core/assert.hpp"
#include "board/board.hpp"
#include "hal/mock/ram_flash.hpp"

namespace wiper::board {
namespace {

constexpr std::uint32_t kControlRateHz = 1000;

class StdoutConsole final : public hal::Console {
 private:
  void do_write(const char* text, std::size_t length) override {
    (void)std::fwrite(text, 1, length, stdout);  // a console that cannot print: nothing to do
  }
  void do_flush() override { (void)std::fflush(stdout); }
};

std::uint64_t monotonic_ns() {
  timespec now{};
  (void)clock_gettime(CLOCK_MONOTONIC, &now);  // cannot fail for CLOCK_MONOTONIC
  return static_cast<std::uint64_t>(now.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(now.tv_nsec);
}

/// Milliseconds of CLOCK_MONOTONIC since init(), wrapping at 2^32 like SysTick's count.
class MonotonicTicks final : public hal::TickSource {
 public:
  void start() { origin_ns_ = monotonic_ns(); }
  std::uint64_t elapsed_ns() const { return monotonic_ns() - origin_ns_; }

 private:
  std::uint32_t do_now() const override {
    return static_cast<std::uint32_t>(elapsed_ns() / 1'000'000u);
  }
  std::uint32_t do_rate_hz() const override { return kControlRateHz; }
  std::uint32_t do_wait_next() override {
    const std::uint32_t start = do_now();
    std::uint32_t current = start;
    while (current == start) {
      const timespec pause{0, 100'000};  // 0.1 ms
      nanosleep(&pause, nullptr);
      current = do_now();
    }
    return current;
  }

  std::uint64_t origin_ns_ = 0;
};

/// What is written can be read back: stands in for a UART with its TX wired to its RX.
class LoopbackSerial final : public hal::ByteTransport {
 private:
  std::size_t do_write(std::span<const std::byte> bytes) override {
    std::size_t written = 0;
    while (written < bytes.size() && count_ < buffer_.size()) {
      buffer_[(head_ + count_) % buffer_.size()] = bytes[written++];
      ++count_;
    }
    return written;
  }
  std::size_t do_read(std::span<std::byte> out) override {
    std::size_t read = 0;
    while (read < out.size() && count_ > 0) {
      out[read++] = buffer_[head_];
      head_ = (head_ + 1) % buffer_.size();
      --count_;
    }
    return read;
  }

  std::array<std::byte, 256> buffer_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

/// The command port on the host: stdin (never waits: polled) and stdout.
class StdioPort final : public hal::ByteTransport {
 private:
  std::size_t do_write(std::span<const std::byte> bytes) override {
    const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), stdout);
    (void)std::fflush(stdout);
    return written;
  }
  std::size_t do_read(std::span<std::byte> out) override {
    pollfd in{STDIN_FILENO, POLLIN, 0};
    if (out.empty() || ::poll(&in, 1, 0) <= 0 || (in.revents & POLLIN) == 0) {
      return 0;
    }
    const ssize_t n = ::read(STDIN_FILENO, out.data(), out.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
};

StdoutConsole g_console;
StdioPort g_command_port;
hal::mock::RamFlash<16, 4096> g_storage;  // records live as long as the process
MonotonicTicks g_ticks;
LoopbackSerial g_serial;

constexpr BoardInfo kInfo{"host", "host", "double", 0};

}  // namespace

void init() {
  g_ticks.start();
}
const BoardInfo& info() {
  return kInfo;
}
hal::Console& console() {
  return g_console;
}
hal::TickSource& ticks() {
  return g_ticks;
}
hal::ByteTransport& serial() {
  return g_serial;
}
hal::ByteTransport& command_port() {
  return g_command_port;
}
hal::FlashStorage& storage() {
  return g_storage;
}
std::span<std::byte> retained_memory() {
  static std::array<std::byte, 64> retained{};  // the process's: a host board never resets warm
  return retained;
}
void kick_watchdog() {}
std::uint32_t bus_interrupts() {
  return 0;  // the host's serial port is a loopback in memory
}
hal::ByteTransport* simulation_bus() {
  return nullptr;  // the host runs the simulated arm in-process (tests, wipe sim)
}
void wait_for_interrupt() {}  // the operating system supervises a host process
bool set_tick_handler(void (*)(bool)) {
  return false;  // no tick interrupt: the caller polls ticks()
}
bool set_deferred_handler(void (*)()) {
  return false;  // no interrupts: the caller runs the work after the tick
}
void request_deferred() {}
StackUsage stack_usage() {
  return {0, 0, 0};
}
std::uint32_t cycle_count() {
  return 0;  // no cycle counter: wall time only (now_ns)
}
std::uint64_t now_ns() {
  return g_ticks.elapsed_ns();
}

void exit(int status) {
  g_console.flush();
  std::exit(status);
}

}  // namespace wiper::board

namespace wiper {

// Weak: the host unit-test runner replaces it with one that fails the current test.
__attribute__((weak)) void assertion_failed(const char* expression, const char* file, int line) {
  (void)std::fflush(stdout);
  (void)std::fprintf(stderr, "\n*** assertion failed: %s\n    at %s:%d\n", expression, file, line);
  std::_Exit(static_cast<int>(board::ExitCode::assertion_failed));
}

}  // namespace wiper

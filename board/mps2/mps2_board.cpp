// The board interface for the QEMU-emulated Arm MPS2 boards (AN385, AN386, AN500). They share
// the peripherals used here; what differs (name, CPU, FPU) comes from the board's board.cmake.

#include <array>
#include <string_view>

#include "algo/core/assert.hpp"
#include "board/board.hpp"
#include "board_config.hpp"
#include "cmsdk_timer.hpp"
#include "cmsdk_uart.hpp"
#include "cmsdk_watchdog.hpp"
#include "cortex_m_registers.hpp"
#include "deferred.hpp"
#include "emulated_flash.hpp"
#include "hal/console_stream.hpp"
#include "semihosting.hpp"
#include "semihosting_console.hpp"
#include "simulation_link.hpp"
#include "startup.hpp"
#include "systick.hpp"

// The emulated flash's bounds (memory.ld).
extern "C" std::byte __wiper_storage_start[];
extern "C" std::byte __wiper_storage_end[];

namespace wiper::board {
namespace {

constexpr std::uint32_t kControlRateHz = 1000;
constexpr std::uint32_t kUartBaudDivisor = 217;  // 25 MHz / 217 = 115200 baud

constinit SemihostingConsole g_console;
constinit SysTickSource g_ticks;
constinit CmsdkUart g_uart{config::kUart0Base};
constinit CmsdkUart g_command_uart{config::kUart1Base};
constinit CmsdkWatchdog g_watchdog{config::kWatchdogBase};
constexpr CmsdkTimer kCycleCounter{config::kTimer0Base};
constexpr std::uint32_t kCyclesPerTick = config::kCoreHz / kControlRateHz;

constexpr BoardInfo kInfo{config::kName, config::kCpu, config::kFpu, config::kCoreHz};

// QEMU's virtual clock follows the host's: a generous timeout, so a stalled CI host does not
// reset a healthy board.
constexpr std::uint32_t kWatchdogTimeoutMs = 1000;

}  // namespace

}  // namespace wiper::board

extern "C" void Uart0Rx_IRQHandler() {
  wiper::board::g_uart.on_receive_interrupt();
}

namespace wiper::board {

void init() {
  // The cycle counter first, SysTick right after: now_ns() relies on them starting together.
  kCycleCounter.start();
  // Both only fail for constants chosen wrongly above: an invariant, not an input.
  const bool ticks_started = g_ticks.start(config::kCoreHz, kControlRateHz);
  WIPER_ASSERT(ticks_started);
  const bool uart_started = g_uart.start(kUartBaudDivisor);
  WIPER_ASSERT(uart_started);
  const bool command_uart_started = g_command_uart.start(kUartBaudDivisor);
  WIPER_ASSERT(command_uart_started);
  // The bus is received in UART0's interrupt, above the control tick (SysTick): a state frame
  // arrives whole while the tick runs.
  cortex_m::reg(cortex_m::kNvicIpr0) = (cortex_m::reg(cortex_m::kNvicIpr0) & ~0xFFu) | 0x40u;
  cortex_m::reg(cortex_m::kScbShpr3) =
      (cortex_m::reg(cortex_m::kScbShpr3) & 0x00FFFFFFu) | (0x80u << 24);
  g_uart.use_receive_interrupt();
  cortex_m::reg(cortex_m::kNvicIser0) = 1u << 0;  // IRQ 0: UART0 RX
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
  return g_uart;
}
namespace {

// The simulation link, when QEMU was started with "bus=TO_ARM,FROM_ARM" among the
// semihosting arguments (anywhere on the line, paths without spaces); nullptr otherwise.
SimulationLink* simulation_link() {
  static SimulationLink link;
  static bool opened = [] {
    std::array<char, 256> line{};
    if (!semihosting::command_line(line)) {
      return false;
    }
    const std::string_view text(line.data());
    const std::size_t at = text.find("bus=");
    if (at == std::string_view::npos) {
      return false;
    }
    std::array<char, 256> to_arm{};
    std::array<char, 256> from_arm{};
    std::size_t i = at + 4;
    std::size_t n = 0;
    for (; i < text.size() && text[i] != ',' && text[i] != ' ' && n + 1 < to_arm.size(); ++i) {
      to_arm[n++] = text[i];
    }
    if (i >= text.size() || text[i] != ',') {
      return false;
    }
    n = 0;
    for (++i; i < text.size() && text[i] != ' ' && n + 1 < from_arm.size(); ++i) {
      from_arm[n++] = text[i];
    }
    return link.open(to_arm.data(), from_arm.data());
  }();
  return opened ? &link : nullptr;
}

}  // namespace

hal::ByteTransport* simulation_bus() {
  SimulationLink* const link = simulation_link();
  return link != nullptr ? &link->bus() : nullptr;
}
hal::ByteTransport& command_port() {
  SimulationLink* const link = simulation_link();
  return link != nullptr ? link->commands() : static_cast<hal::ByteTransport&>(g_command_uart);
}
hal::FlashStorage& storage() {
  static EmulatedFlash flash(
      std::span<std::byte>(__wiper_storage_start,
                           static_cast<std::size_t>(__wiper_storage_end - __wiper_storage_start)),
      config::kStorageSectorBytes);
  return flash;
}
std::span<std::byte> retained_memory() {
  // In .noinit (sections.ld): QEMU's system reset reloads the image, not this.
  alignas(4) static std::byte retained[64] __attribute__((section(".noinit")));
  return retained;
}
std::uint32_t bus_interrupts() {
  return g_uart.receive_interrupts();  // the CMSDK UART sends by polling: receive only
}
void kick_watchdog() {
  g_watchdog.kick(config::kCoreHz / 1000u * kWatchdogTimeoutMs);
}

namespace cortex_m {

void begin_fatal_report() {
  g_console.keep_alive_with([] { g_watchdog.reload_if_started(); });
}

}  // namespace cortex_m
void wait_for_interrupt() {
  asm volatile("wfi");
}
bool set_tick_handler(void (*handler)(bool)) {
  set_systick_handler(handler);
  return true;
}
bool set_deferred_handler(void (*handler)()) {
  set_pendsv_handler(handler);
  return true;
}
void request_deferred() {
  request_pendsv();
}
StackUsage stack_usage() {
  return cortex_m::stack_usage();
}

std::uint32_t cycle_count() {
  return kCycleCounter.cycles();
}

std::uint64_t now_ns() {
  static_assert(1'000'000'000u % config::kCoreHz == 0, "whole nanoseconds per core cycle");
  // The timer has the exact cycle count modulo 2^32 (171 s at 25 MHz); the tick count, started
  // with it, places the reading within a tick or two. SysTick's own counter is not used: QEMU
  // can show it reloaded before the wrap is pending, a reading one period early.
  std::uint32_t tick;
  std::uint32_t cycles;
  do {
    tick = g_ticks.now();
    cycles = kCycleCounter.cycles();
  } while (tick != g_ticks.now());
  const std::uint64_t coarse = std::uint64_t{tick} * kCyclesPerTick;
  const auto ahead = static_cast<std::int32_t>(cycles - static_cast<std::uint32_t>(coarse));
  const std::uint64_t exact = coarse + static_cast<std::uint64_t>(static_cast<std::int64_t>(ahead));
  return exact * (1'000'000'000u / config::kCoreHz);
}

void exit(int status) {
  if (cortex_m::stack_overflowed()) {
    cortex_m::begin_fatal_report();
    hal::ConsoleStream(g_console)
        << "\n*** stack overflow (its lowest word, above the guard, lost its paint)\n";
    cortex_m::fatal_exit(ExitCode::stack_overflow);
  }
  g_console.flush();
  semihosting::exit(status);
}

}  // namespace wiper::board

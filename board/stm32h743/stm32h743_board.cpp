// The board interface on the STM32H743ZI (NUCLEO-H743ZI2): the joint-torque bus on USART1
// (PB6 TX, PB7 RX, 4 Mbit/s), the command port and the console sharing USART3 (PD8 TX, PD9 RX,
// 115 200 baud: the ST-LINK's virtual COM port), the control tick from SysTick, the nanosecond
// clock from the DWT cycle counter, storage in flash bank 2, and IWDG1 as the watchdog.

#include <array>
#include <cstddef>
#include <numeric>

#include "algo/core/assert.hpp"
#include "board/board.hpp"
#include "clocks.hpp"
#include "deferred.hpp"
#include "flash_bank2.hpp"
#include "hal/console_stream.hpp"
#include "mpu.hpp"
#include "startup.hpp"
#include "stm32h743_board.hpp"
#include "stm32h743_registers.hpp"
#include "systick.hpp"
#include "usart.hpp"

namespace wiper::board::stm32h743 {

void enable_clock(std::uintptr_t enable_register, std::uint32_t bits) {
  reg(enable_register) = reg(enable_register) | bits;
  read_back(enable_register);
}

// The function, speed and pull first, the mode last: set the other way round, the pin ran the
// alternate function its AFR held at reset (AF0) for a moment after MODER switched it.
void route_pin(std::uintptr_t port, std::uint32_t pin, std::uint32_t function) {
  const std::uintptr_t afr = port + (pin < 8 ? kGpioAfrl : kGpioAfrh);
  const std::uint32_t four_bits = (pin % 8u) * 4u;
  reg(afr) = (reg(afr) & ~(0xFu << four_bits)) | (function << four_bits);
  const std::uint32_t two_bits = pin * 2u;
  reg(port + kGpioOspeedr) = (reg(port + kGpioOspeedr) & ~(0x3u << two_bits)) | (0x2u << two_bits);
  reg(port + kGpioPupdr) = (reg(port + kGpioPupdr) & ~(0x3u << two_bits)) | (0x1u << two_bits);
  reg(port + kGpioModer) = (reg(port + kGpioModer) & ~(0x3u << two_bits)) | (0x2u << two_bits);
}

}  // namespace wiper::board::stm32h743

namespace wiper::board {
namespace {

using namespace stm32h743;

constexpr std::uint32_t kControlRateHz = 1000;
constexpr std::uint32_t kBusBaud = 4'000'000;  // 120 MHz APB2 / 30, oversampling by 16
constexpr std::uint32_t kCommandBaud = 115'200;
constexpr std::uint32_t kAlternateFunctionUsart = 7;  // AF7 on PB6/PB7 and PD8/PD9
// Priorities (upper four bits; lower is more urgent). The USARTs preempt SysTick: a control
// tick computed in the SysTick exception must not hold off the bus's receive interrupt for
// longer than its FIFO covers (microseconds at 4 Mbit/s). The bus preempts the command port.
constexpr std::uint8_t kBusPriority = 0x40;
constexpr std::uint8_t kCommandPriority = 0x80;
constexpr std::uint8_t kSysTickPriority = 0xC0;
// IWDG1: LSI / 4 = 8 kHz, 400 counts = 50 ms (46..54 ms over the LSI's tolerance).
constexpr std::uint32_t kWatchdogPrescaler = 0;
constexpr std::uint32_t kWatchdogReload = 400 - 1;
constexpr std::uint32_t kWatchdogUpdatePolls = 100'000;

// Ring sizes: the bus moves up to 400 bytes per 1 ms control tick; the command port's transmit
// ring also carries the console's text.
constinit std::array<std::byte, 1024> g_bus_rx{};
constinit std::array<std::byte, 1024> g_bus_tx{};
constinit std::array<std::byte, 256> g_command_rx{};
constinit std::array<std::byte, 1024> g_command_tx{};
constinit Usart g_bus{kUsart1, kIrqUsart1, g_bus_rx, g_bus_tx};
constinit Usart g_command{kUsart3, kIrqUsart3, g_command_rx, g_command_tx};
constinit UsartConsole g_console{g_command};
constinit SysTickSource g_ticks;
constinit FlashBank2 g_storage;

constinit BoardInfo g_info{"stm32h743", "cortex-m7", "double", 0};
bool g_initialised = false;
Clocks g_clocks;
bool g_watchdog_started = false;
std::uint32_t g_cycles_per_tick = 0;
// Nanoseconds per core cycle as a reduced fraction (25/12 at 480 MHz).
std::uint32_t g_ns_numerator = 0;
std::uint32_t g_ns_denominator = 1;

void start_cycle_counter() {
  enable_cycle_counter();  // on since start_clocks(), which times its waits on it
  reg(kDwtCyccnt) = 0;
}

void reload_watchdog_if_started() {
  if (g_watchdog_started) {
    reg(kIwdgKr) = kIwdgKeyReload;
  }
}

[[noreturn]] void halt() {
  // Interrupts off, nothing more on the wire: the arm, no longer commanded, brakes on the bus
  // timeout, and IWDG1 (if kick_watchdog() started it) resets the board within 50 ms. Without
  // the watchdog the core stays here for a debugger to inspect.
  asm volatile("cpsid i" ::: "memory");
  while (true) {
    asm volatile("wfi");
  }
}

}  // namespace

void init() {
  if (g_initialised) {
    return;  // clocks and peripherals are set up once per reset
  }
  g_initialised = true;
  g_clocks = start_clocks();
  const Clocks& clocks = g_clocks;
  g_info.core_hz = clocks.core_hz;
  const std::uint32_t common = std::gcd(1'000'000'000u, clocks.core_hz);
  g_ns_numerator = 1'000'000'000u / common;
  g_ns_denominator = clocks.core_hz / common;
  g_cycles_per_tick = clocks.core_hz / kControlRateHz;

  // The console first (USART3 on the ST-LINK's port), so that whatever fails after it is
  // reported: the clocks' fault, SysTick's and the bus's start.
  enable_clock(kRccAhb4enr, kAhb4enrGpioben | kAhb4enrGpioden);
  enable_clock(kRccApb2enr, kApb2enrUsart1en);
  enable_clock(kRccApb1lenr, kApb1lenrUsart3en);
  // Kernel clocks: USART1 from PCLK2, USART3 from PCLK1 (the reset choice, made explicit).
  reg(kRccD2ccip2r) = reg(kRccD2ccip2r) & ~(kD2ccip2rUsart16selMask | kD2ccip2rUsart234578selMask);
  route_pin(kGpioD, 8, kAlternateFunctionUsart);  // USART3_TX
  route_pin(kGpioD, 9, kAlternateFunctionUsart);  // USART3_RX
  // These only fail for constants chosen wrongly above: an invariant, not an input.
  const bool command_started = g_command.start(clocks.pclk1_hz, kCommandBaud, kCommandPriority);
  WIPER_ASSERT(command_started);
  if (clocks.fault != nullptr) {
    hal::ConsoleStream(g_console) << "stm32h743: " << clocks.fault
                                  << " never ready: running on the 64 MHz HSI\n";
  } else if (clocks.source == ClockSource::pll_from_hsi) {
    hal::ConsoleStream(g_console) << "stm32h743: no HSE, PLL1 runs from the HSI\n";
  }
  if (cortex_m::mpu::stack_guard_bytes() == 0) {
    hal::ConsoleStream(g_console) << "stm32h743: the MPU's map did not take: it is off, the "
                                     "stack has no guard\n";
  }

  // The cycle counter first, SysTick right after: now_ns() relies on them starting together.
  start_cycle_counter();
  const bool ticks_started = g_ticks.start(clocks.core_hz, kControlRateHz);
  WIPER_ASSERT(ticks_started);
  *reinterpret_cast<volatile std::uint8_t*>(kScbShprSysTick) = kSysTickPriority;

  route_pin(kGpioB, 6, kAlternateFunctionUsart);  // USART1_TX
  route_pin(kGpioB, 7, kAlternateFunctionUsart);  // USART1_RX
  const bool bus_started = g_bus.start(clocks.pclk2_hz, kBusBaud, kBusPriority);
  WIPER_ASSERT(bus_started);

  g_storage.start(clocks.core_hz, reload_watchdog_if_started);
}

const BoardInfo& info() {
  return g_info;
}
hal::Console& console() {
  return g_console;
}
hal::TickSource& ticks() {
  return g_ticks;
}
hal::ByteTransport* simulation_bus() {
  return nullptr;  // real hardware: the arm is on USART1
}
void wait_for_interrupt() {
  asm volatile("wfi");
}
bool set_tick_handler(void (*handler)(bool previous_overran)) {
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
hal::ByteTransport& serial() {
  return g_bus;
}
hal::ByteTransport& command_port() {
  return g_command;
}
hal::FlashStorage& storage() {
  return g_storage;
}

const stm32h743::Clocks& stm32h743::running_clocks() {
  return g_clocks;
}
const stm32h743::Usart& stm32h743::bus_usart() {
  return g_bus;
}
stm32h743::FlashBank2& stm32h743::flash_bank2() {
  return g_storage;
}

std::span<std::byte> retained_memory() {
  // None yet: how the ECC-protected SRAM answers a read of words not written since power-on
  // is unchecked on this board (RM0433, RAMECC), so the wipe's progress is kept in flash (on
  // stop and fault) until a retained region (the backup SRAM) is tried on the bench.
  return {};
}
std::uint32_t bus_interrupts() {
  return g_bus.interrupts();
}
void kick_watchdog() {
  if (!g_watchdog_started) {
    reg(kDbgmcuApb4fz1) = reg(kDbgmcuApb4fz1) | kApb4fz1WdgLsd1;  // no resets at a breakpoint
    reg(kIwdgKr) = kIwdgKeyStart;                                 // starts the LSI too
    reg(kIwdgKr) = kIwdgKeyAccess;
    reg(kIwdgPr) = kWatchdogPrescaler;
    reg(kIwdgRlr) = kWatchdogReload;
    for (std::uint32_t poll = 0; poll < kWatchdogUpdatePolls && reg(kIwdgSr) != 0; ++poll) {
    }
    g_watchdog_started = true;
  }
  reg(kIwdgKr) = kIwdgKeyReload;
}

std::uint32_t cycle_count() {
  return reg(kDwtCyccnt);
}

std::uint64_t now_ns() {
  if (g_cycles_per_tick == 0) {
    return 0;  // before init()
  }
  // CYCCNT has the exact cycle count modulo 2^32 (it wraps every 8.9 s at 480 MHz); the tick
  // count, started with it, places the reading within a tick or two. Together: the full count.
  std::uint32_t tick;
  std::uint32_t cycles;
  do {
    tick = g_ticks.now();
    cycles = reg(kDwtCyccnt);
  } while (tick != g_ticks.now());
  const std::uint64_t coarse = std::uint64_t{tick} * g_cycles_per_tick;
  const auto ahead = static_cast<std::int32_t>(cycles - static_cast<std::uint32_t>(coarse));
  const std::uint64_t exact = coarse + static_cast<std::uint64_t>(static_cast<std::int64_t>(ahead));
  return exact * g_ns_numerator / g_ns_denominator;
}

StackUsage stack_usage() {
  return cortex_m::stack_usage();
}

void exit(int status) {
  if (cortex_m::stack_overflowed()) {
    cortex_m::begin_fatal_report();
    hal::ConsoleStream(g_console)
        << "\n*** stack overflow (its lowest word, above the guard, lost its paint)\n";
    cortex_m::fatal_exit(ExitCode::stack_overflow);
  }
  hal::ConsoleStream(g_console) << "exit " << status << ", halted\n";
  g_console.flush();
  halt();
}

namespace cortex_m {

void begin_fatal_report() {
  g_command.keep_alive_with(&reload_watchdog_if_started);
}

// On hardware there is no host to take an exit status: print it and halt (see halt()).
void fatal_exit(ExitCode code) {
  hal::ConsoleStream(g_console) << "*** halted, status " << static_cast<int>(code) << '\n';
  g_console.flush();
  halt();
}

}  // namespace cortex_m

}  // namespace wiper::board

extern "C" void USART1_IRQHandler() {
  wiper::board::g_bus.service();
}

extern "C" void USART3_IRQHandler() {
  wiper::board::g_command.service();
}

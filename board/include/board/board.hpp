#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/byte_transport.hpp"
#include "hal/console.hpp"
#include "hal/flash_storage.hpp"
#include "hal/tick_source.hpp"

// The one interface a board offers the firmware. Exactly one board library is linked into an
// image (chosen by WIPER_BOARD at configure time), so these are plain functions: bring-up is
// global by nature. Everything past bring-up is handed on as hal interfaces (dependency
// injection), so the code that uses them runs unchanged against the host mock.

namespace wiper::board {

/// What the board is, for banners and logs.
struct BoardInfo {
  const char* name;       ///< board folder name, e.g. "mps2-an386"
  const char* cpu;        ///< e.g. "cortex-m4f"
  const char* fpu;        ///< "none", "single" or "double"
  std::uint32_t core_hz;  ///< core clock (0 where unknown, e.g. the host)
};

/// How much of the main stack has been touched since reset (painted at reset on target).
struct StackUsage {
  std::uint32_t used_bytes;
  std::uint32_t size_bytes;
  std::uint32_t guard_bytes;  ///< no-access guard below it (the MPU's), 0 if none
};

/// Exit statuses a board reports to QEMU (SYS_EXIT_EXTENDED) or the host shell. Test images
/// return the number of failed tests, capped below these.
enum class ExitCode : int {
  success = 0,
  assertion_failed = 100,  ///< WIPER_ASSERT / eigen_assert
  hard_fault = 101,        ///< HardFault (the fault registers are printed first)
  stack_overflow = 102,    ///< the stack's guard paint was overwritten
  unexpected_interrupt = 103,
  aborted = 104,  ///< abort() or a pure virtual call
};

/// Clocks, the control tick (1 kHz), the serial port and the console. Call once, first.
void init();

const BoardInfo& info();

/// Human-readable text: semihosting in QEMU, stdout on the host.
hal::Console& console();

/// The 1 kHz control tick.
hal::TickSource& ticks();

/// Runs `handler` from the tick interrupt at every tick, above the main loop (nullptr stops
/// it); its argument says whether its previous run overran its period. False where the board
/// has no tick interrupt (the host): the caller then polls ticks().wait_next() and runs the
/// handler itself.
bool set_tick_handler(void (*handler)(bool previous_overran));

/// Runs `handler` in the board's deferred interrupt (PendSV on Cortex-M, the lowest priority)
/// whenever request_deferred() asks: below the tick, which preempts it, and above the main
/// loop, whose long jobs it preempts. For the tick's work that must not wait for the main loop
/// and does not fit the tick (the damping design). nullptr stops it. False where the board has
/// none (the host): the caller then runs it after the tick.
bool set_deferred_handler(void (*handler)());
/// Pends the deferred interrupt (from the tick: it runs once the tick returns).
void request_deferred();

/// The serial port to the arm: the joint-torque bus (CMSDK UART0 on the MPS2 boards).
hal::ByteTransport& serial();

/// The bus to a simulated arm, where the emulator offers one: an MPS2 image whose semihosting
/// arguments hold `bus=TO_ARM,FROM_ARM` talks to `arm_sim --fifo` through those host FIFOs
/// (the simulation link, docs/firmware.md), the arm stepping once per tick on the board's time.
/// nullptr otherwise, and on hardware.
hal::ByteTransport* simulation_bus();

/// The bench's command port (docs/commands.md): CMSDK UART1 on the MPS2 boards, or the
/// simulation link's command channel when there is one (the bench then types through arm_sim,
/// on the board's time).
hal::ByteTransport& command_port();

/// Non-volatile storage for the application's records (docs/persistence.md).
hal::FlashStorage& storage();
/// RAM that keeps its contents across a warm reset (the watchdog's, a system reset) but not a
/// power cycle: startup neither loads nor zeroes it, so it holds what the last run left or
/// power-on garbage (its user frames it with a CRC). Empty where the board keeps none.
std::span<std::byte> retained_memory();

/// Starts the watchdog (first call) and restarts its count: the firmware starts it right after
/// init(), then its tick calls it while the main loop is alive; if that stops, the board resets
/// and the arm, no longer commanded, brakes (the bus's timeout rule). Images that never call it
/// (the test images) run without a watchdog.
void kick_watchdog();

/// Interrupts the serial port's driver (the joint bus) has taken since init(): its load on the
/// control tick, which they preempt. 0 where nothing interrupts (the host).
std::uint32_t bus_interrupts();

/// Sleeps until the next interrupt (WFI on Cortex-M; returns at once on the host). For a loop
/// that waits on an interrupt-fed input: in QEMU it also lets the emulator's I/O run.
void wait_for_interrupt();

/// Monotonic nanoseconds since init(), for measurements (not for control: use ticks()). On
/// Cortex-M it is derived from SysTick (one core clock of resolution, 40 ns at 25 MHz); in QEMU
/// it is virtual time, which under `-icount shift=0` advances exactly 1 ns per instruction.
std::uint64_t now_ns();

/// The core's cycle counter, modulo 2^32 (DWT CYCCNT on the stm32h743; on the MPS2 boards the
/// CMSDK timer, which counts the core clock; 0 on the host, which has none): for figures a
/// bench compares with a datasheet's cycles. info().core_hz converts.
std::uint32_t cycle_count();
/// Current stack use (high-water mark on target; zero on the host, where the OS owns the stack).
StackUsage stack_usage();

/// Flushes the console and ends the program with `status` (QEMU exits with it).
[[noreturn]] void exit(int status);

}  // namespace wiper::board

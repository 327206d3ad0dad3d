// wiper firmware entry point: bring the board up, self-check, then run the application — the
// control tick in the board's tick interrupt, the tick's deferred work (the damping design) in
// the deferred interrupt right after it, the background (commands, learning, planning) in the
// main loop — until the bench sends `exit`.

#include <algorithm>
#include <optional>

#include "application.hpp"
#include "board/board.hpp"
#include "boot_count.hpp"
#include "hal/bus/cobs_frame_transport.hpp"
#include "hal/console_stream.hpp"
#include "main_loop_watch.hpp"
#include "self_check.hpp"
#include "timed_transport.hpp"

namespace {

wiper::firmware::Application g_application;
// The tick feeds the watchdog while the main loop beats (issue 21): 10 s of ticks without a
// beat is a stuck main loop. The longest work in one background() call is a plan, which beats
// from its search; learning, a frame's reach check and a record's write take well under that.
constexpr std::uint32_t kMainLoopStallTicks = 10'000;
constinit wiper::firmware::MainLoopWatch g_main_loop(kMainLoopStallTicks);

void main_loop_alive() {
  g_main_loop.beat();
}

void feed_watchdog_if_alive() {
  if (g_main_loop.feed_due()) {
    wiper::board::kick_watchdog();
  }
}
// Set when the bus is the emulator's simulation bus: its host I/O is left out of the tick's cost.
const wiper::firmware::TimedTransport* g_host_io = nullptr;

std::uint64_t host_io_ns() {
  return g_host_io != nullptr ? g_host_io->spent_ns() : 0;
}

// The board's clock without the simulation bus's host I/O: the tick's parts are timed on it.
std::uint64_t board_time_ns() {
  return wiper::board::now_ns() - host_io_ns();
}

// One control tick, timed (board::now_ns: instructions under QEMU -icount shift=0), without
// the simulation bus's host I/O.
void timed_tick(bool previous_overran) {
  const std::uint64_t start = wiper::board::now_ns();
  const std::uint32_t start_cycles = wiper::board::cycle_count();
  const std::uint64_t io_before = host_io_ns();
  g_application.control_tick(previous_overran);
  const std::uint32_t cycles = wiper::board::cycle_count() - start_cycles;
  const std::uint64_t io = host_io_ns() - io_before;
  g_application.note_tick_duration(wiper::board::now_ns() - start - io, cycles);
}

// Whether the board has a deferred interrupt (set_deferred_handler); without one the main loop
// runs the deferred work after each tick.
bool g_deferred_interrupt = false;

void deferred() {
  g_application.deferred();
}

void control_tick(bool previous_overran) {
  timed_tick(previous_overran);
  feed_watchdog_if_alive();
  if (g_deferred_interrupt && g_application.deferred_due()) {
    wiper::board::request_deferred();
  }
}

// Under lock-step pacing the tick interrupt only keeps the watchdog fed: the main loop ticks.
void watchdog_only(bool /*previous_overran*/) {
  feed_watchdog_if_alive();
}

// Lock-step: a tick once the arm has answered the last command (or after 20 ms of silence, so
// the link still steps without an arm), then one piece of background work. A long job (learn,
// plan) holds the next tick back: the simulated arm's time stands still meanwhile.
void run_lockstep() {
  constexpr std::uint64_t kSilenceNs = 20'000'000;
  std::uint64_t last_tick_ns = wiper::board::now_ns();
  while (g_application.lockstep() && !g_application.exit_requested()) {
    main_loop_alive();
    const bool answered = g_application.poll_answer();
    if (answered || wiper::board::now_ns() - last_tick_ns > kSilenceNs) {
      timed_tick(false);
      g_application.deferred();
      last_tick_ns = wiper::board::now_ns();
    } else if (!g_application.background_pending()) {
      wiper::board::wait_for_interrupt();  // a received byte or the tick wakes it
    }
    g_application.background();
  }
  (void)wiper::board::set_tick_handler(&control_tick);  // back to the tick interrupt
}

}  // namespace

int main() {
  using namespace wiper;
  board::init();
  // The watchdog from here on (issue 21): a start that hangs in the self-check or the
  // application's init resets the board too, and IWDG1's start, which waits for its prescaler
  // and reload to take (~0.3 ms), is paid here, not inside the first tick. The self-check
  // (10 ms of ticks) and the application's init (22 500 instructions from empty storage, in
  // QEMU's exact count) each take far less than the stm32h743's 50 ms.
  board::kick_watchdog();
  hal::ConsoleStream out(board::console());
  const board::BoardInfo& info = board::info();
  out << "wiper " << WIPER_VERSION << " on " << info.name << " (" << info.cpu << ", FPU "
      << info.fpu << ")\n";

  if (!firmware::run_self_check(board::console(), board::ticks(), board::serial())) {
    board::console().flush();
    return 1;
  }

  board::kick_watchdog();

  // The bus: COBS-framed JTB v1 on the serial port (docs/bus-protocol.md), or on the
  // emulator's simulation link (docs/firmware.md), whose command port is then the board's too.
  hal::ByteTransport* const simulated = board::simulation_bus();
  static std::optional<firmware::TimedTransport> timed_simulation;
  if (simulated != nullptr) {
    timed_simulation.emplace(*simulated, &board::now_ns);
    g_host_io = &*timed_simulation;
  }
  static hal::bus::CobsFrameTransport bus(
      simulated != nullptr ? static_cast<hal::ByteTransport&>(*timed_simulation) : board::serial());
  firmware::Application::Ports ports;
  ports.bus = &bus;
  ports.commands = &board::command_port();
  ports.storage = &board::storage();
  // The retained RAM: the wipe's progress, then the boot count that numbers the bus session.
  const std::span<std::byte> retained = board::retained_memory();
  const std::size_t progress_bytes = std::min(retained.size(), firmware::RetainedProgress::kBytes);
  ports.retained = retained.first(progress_bytes);
  ports.bus_session = firmware::count_boot(retained.subspan(progress_bytes));
  ports.clock_ns = &board_time_ns;
  ports.alive = &main_loop_alive;
  const Status started = g_application.init(ports);
  board::kick_watchdog();
  if (started != Status::ok) {
    out << "application: " << to_string(started) << "\n";
    board::console().flush();
    return 1;
  }
  if (simulated != nullptr) {
    out << "application: bus to a simulated arm (semihosting FIFOs)\n";
  }
  out << "application: boot " << ports.bus_session << " since power-on (the bus session)\n";
  out << "application: ready (commands on the command port, docs/commands.md)\n";
  board::console().flush();

  g_deferred_interrupt = board::set_deferred_handler(&deferred);
  if (board::set_tick_handler(&control_tick)) {
    while (!g_application.exit_requested()) {
      if (g_application.lockstep()) {
        (void)board::set_tick_handler(&watchdog_only);
        run_lockstep();
        continue;
      }
      main_loop_alive();
      g_application.background();
      if (!g_application.background_pending()) {
        board::wait_for_interrupt();  // the tick (or a received byte) wakes it
      }
    }
    (void)board::set_tick_handler(nullptr);
    (void)board::set_deferred_handler(nullptr);
  } else {
    bool overran = false;
    std::uint32_t last = board::ticks().now();
    while (!g_application.exit_requested()) {
      const std::uint32_t now = board::ticks().wait_next();
      overran = now - last > 1;
      last = now;
      main_loop_alive();
      control_tick(overran);
      g_application.deferred();
      g_application.background();
    }
  }

  const board::StackUsage stack = board::stack_usage();
  if (stack.size_bytes > 0) {
    out << "stack: " << stack.used_bytes << " of " << stack.size_bytes << " bytes used, guard "
        << stack.guard_bytes << " bytes\n";
  }
  const firmware::Application::Counters& counters = g_application.counters();
  out << "application: " << counters.ticks.load() << " ticks, " << counters.overruns.load()
      << " overruns, the longest tick " << counters.tick_max_ns.load() << " ns ("
      << counters.tick_max_execute_ns.load() << " ns in execute)\n";
  board::console().flush();
  return 0;
}

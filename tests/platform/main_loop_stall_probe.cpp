// A main loop that stops while the tick runs on must end in the watchdog (issue 21): the tick
// feeds the board's watchdog through firmware/main_loop_watch.hpp as the firmware's does. The
// main loop beats for 2 s, twice the MPS2 watchdog's 1 s (so the feeding works), then waits
// forever without a beat; 0.1 s later the tick stops feeding, and the watchdog's interrupt, the
// MPS2's NMI, ends the image ("unexpected exception 2", exit 103). On hardware it resets.

#include <cstdint>

#include "board/board.hpp"
#include "hal/console_stream.hpp"
#include "main_loop_watch.hpp"

namespace {

constexpr std::uint32_t kStallTicks = 100;
constexpr std::uint32_t kBeatingTicks = 2000;
constinit wiper::firmware::MainLoopWatch g_watch(kStallTicks);

void tick(bool /*previous_overran*/) {
  if (g_watch.feed_due()) {
    wiper::board::kick_watchdog();
  }
}

}  // namespace

int main() {
  using namespace wiper;
  board::init();
  hal::ConsoleStream out(board::console());
  if (!board::set_tick_handler(&tick)) {
    out << "no tick interrupt on this board\n";
    return 1;
  }
  const std::uint32_t start = board::ticks().now();
  while (board::ticks().now() - start < kBeatingTicks) {
    g_watch.beat();
    board::wait_for_interrupt();
  }
  out << "main loop alive for " << kBeatingTicks << " ticks, now stalled\n";
  board::console().flush();
  while (true) {
    board::wait_for_interrupt();  // stuck: no beat
  }
}

#pragma once

namespace wiper::board {

/// Work the control tick hands on to run right after it, below it and above the main loop:
/// the PendSV exception at the lowest priority. The tick pends it (request_pendsv()); it runs
/// when the tick returns, is preempted by the next tick, and preempts the main loop's long jobs.
/// `handler` nullptr: none.
void set_pendsv_handler(void (*handler)());
void request_pendsv();

}  // namespace wiper::board

// The application's 1 ms control tick (docs/firmware.md, "Two contexts"): the control loop
// (algo/control/control_loop.hpp) and the application's states around it. Runs in the tick
// interrupt (or the lock-step loop); shares only atomics with the background.
#include "application.hpp"

namespace wiper::firmware {
namespace {

// A sample wipes when the tool presses with this fraction of the force set-point or more.
constexpr float kPressingFraction = 0.2f;
// ... with the tool this near the surface's plane: the joint torques cannot tell the table's
// push from a hand lifting the tool off it (both push it away along n), its height can.
constexpr float kPressingBandM = 0.01f;

}  // namespace

void Application::control_tick(bool previous_overran) {
  counters_.ticks.fetch_add(1);
  if (previous_overran) {
    counters_.overruns.fetch_add(1);
    if (++consecutive_overruns_ >= kOverrunsToHold) {
      hold_requested_ = true;  // the loop cannot keep its period: let the joints hold
    }
  } else {
    consecutive_overruns_ = 0;
  }
  Request request = request_.exchange(Request::none);
  if (stall_hold_pending_) {
    stall_hold_pending_ = false;
    if (request == Request::none) {
      request = Request::hold;  // the stall watchdog's; a command of the bench's goes first
    }
  }
  const Loop::Tick& tick = loop_.tick(*link_, to_loop(request), hold_requested_, &execution_plan_,
                                      execution_first_copy_);
  link_state_.store(link_->state());
  follow_loop(request, tick);
  time_us_.store(link_->time_us() + 1000);
}

// The application's states after the loop's tick: what its request came to, its faults, and
// in TEACH and EXECUTE what the law measured.
void Application::follow_loop(Request request, const Loop::Tick& tick) {
  if (!tick.answered) {
    counters_.bus_missed.fetch_add(1);
  }
  if (tick.law_failed) {
    counters_.law_errors.fetch_add(1);
  }
  controller_started_.store(loop_.started());
  if (state_.load() == AppState::fault && !loop_.faulted()) {
    hold_requested_ = false;  // reset: at its request, or once the arm cleared its own fault
    consecutive_overruns_ = 0;
    (void)transition(AppState::fault, AppState::idle);
  }
  if (tick.request != Status::ok) {
    request_error_.store(tick.request);
  }
  if (loop_.faulted()) {
    state_.store(AppState::fault);  // torque off; the joints brake (the bus rules)
    return;
  }
  if (!tick.law_ran) {
    // Not commanding torque: a wipe or a teach in progress is abandoned.
    if (state_.load() == AppState::execute || state_.load() == AppState::teach) {
      state_.store(AppState::idle);
    }
    return;
  }
  const AppState now = state_.load();
  const bool applied = tick.request == Status::ok;
  switch (request) {
    case Request::teach:
      if (applied) {
        state_.store(AppState::teach);
      }
      break;
    case Request::stop_teaching:
      state_.store(AppState::learn);  // the background finishes the recording (O(samples))
      break;
    case Request::hold:
      if (now == AppState::teach || now == AppState::execute || now == AppState::done) {
        state_.store(AppState::idle);
      }
      break;
    case Request::execute:
      if (applied) {
        periods_.store(0);
        in_stroke_ = false;
        braked_ticks_ = 0;
        state_.store(AppState::execute);
      }
      break;
    default:
      break;
  }
  last_tick_ = tick.law;
  tool_x_.store(last_tick_.tool_plane.x());
  tool_y_.store(last_tick_.tool_plane.y());
  phase_.store(last_tick_.phase);
  if (state_.load() == AppState::teach) {
    (void)recorder().add(last_tick_.tool_plane.x(), last_tick_.tool_plane.y());
  }
  if (state_.load() == AppState::execute) {
    const std::uint32_t time_us = link_->time_us();
    const bool stroke = last_tick_.execution == ExecutionState::stroke;
    if (stroke && !in_stroke_) {
      stroke_begin_us_ = time_us;
    }
    in_stroke_ = stroke;
    if (last_tick_.wrapped) {
      wrap_time_us_.store(time_us);
      wrap_begin_us_.store(stroke_begin_us_);
      stroke_begin_us_ = time_us;  // a copy's next period, if it has one
      wrap_copy_.store(last_tick_.placement);
      periods_.fetch_add(1);
      next_copy_.store(static_cast<std::uint16_t>(last_tick_.placement + 1));  // one period each
    }
    // Pressing (the bench's measure: a fifth of the set-point or more, from the joint torques,
    // on the surface): the deferred work marks it on the record of what was wiped.
    const float height = last_tick_.tool_plane.z();
    if (last_tick_.impedance.estimated_normal_force_n >= kPressingFraction * force_n_.load() &&
        height <= kPressingBandM && height >= -kPressingBandM) {
      pressed_x_.store(last_tick_.tool_plane.x());
      pressed_y_.store(last_tick_.tool_plane.y());
      pressed_sequence_.fetch_add(1);
    }
    if (last_tick_.execution == ExecutionState::done) {
      (void)transition(AppState::execute, AppState::done);  // the loop holds there
    }
    watch_for_a_stall();
  }
}

// The stall watchdog: a phase braked (the tool held, or stuck) for the stall limit asks the next
// tick for HOLD, as the `stop` command would, and tells the bench which copy stalled.
void Application::watch_for_a_stall() {
  if (state_.load() != AppState::execute || !(last_tick_.braking < kStalledBraking)) {
    braked_ticks_ = 0;
    return;
  }
  if (++braked_ticks_ < stall_limit_ticks_.load()) {
    return;
  }
  braked_ticks_ = 0;
  stall_hold_pending_ = true;
  stalled_copy_.store(last_tick_.placement);
  stalled_.store(true);
}

LoopRequest Application::to_loop(Request request) {
  switch (request) {
    case Request::teach:
      return LoopRequest::teach;
    case Request::stop_teaching:
    case Request::hold:
      return LoopRequest::hold;
    case Request::execute:
      return LoopRequest::execute;
    case Request::fault_reset:
      return LoopRequest::fault_reset;
    case Request::none:
      break;
  }
  return LoopRequest::none;
}

void Application::note_tick_duration(std::uint64_t ns, std::uint32_t cycles) {
  if (cycles > counters_.tick_max_cycles.load()) {
    counters_.tick_max_cycles.store(cycles);
  }
  const auto clipped = static_cast<std::uint32_t>(ns < 0xFFFFFFFFu ? ns : 0xFFFFFFFFu);
  if (clipped > counters_.tick_max_ns.load()) {
    counters_.tick_max_ns.store(clipped);
    counters_.tick_max_at_us.store(link_->time_us());
  }
  if (state_.load() == AppState::execute && clipped > counters_.tick_max_execute_ns.load()) {
    counters_.tick_max_execute_ns.store(clipped);
  }
}

bool Application::poll_answer() {
  return link_->poll_answer();
}

}  // namespace wiper::firmware

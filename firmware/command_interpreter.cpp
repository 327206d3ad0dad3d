// The bench's commands (docs/commands.md), served by Application::background(): each checks the
// state and its arguments, answers `ok VERB …` or `error VERB CAUSE WHY` and hands work to the
// tick (a request) or to the background (LEARN, PLAN). Nothing changes on an error.
#include "application.hpp"

#include <cmath>

#include "algo/geometry/polygon.hpp"

namespace wiper::firmware {
namespace {

template <typename Polygon>
Status parse_polygon(std::span<const std::string_view> words, Polygon& out) {
  Polygon polygon;
  for (const std::string_view word : words) {
    Point2<float> p;
    WIPER_TRY(parse_point(word, p));
    WIPER_TRY(polygon.push_back(p));
  }
  if (polygon.size() < 3) {
    return Status::too_few_vertices;
  }
  out = polygon;
  return Status::ok;
}

// A command's one argument, a number within [low, high]: malformed_input for none or more,
// the number's own error, out_of_range outside; `out` is written only on ok.
Status parse_one_number_within(const ConsoleCommand& command, float low, float high, float& out) {
  float value = 0.0f;
  WIPER_TRY(command.count == 1 ? parse_number(command.arguments[0], value)
                               : Status::malformed_input);
  if (!(value >= low && value <= high)) {
    return Status::out_of_range;
  }
  out = value;
  return Status::ok;
}

}  // namespace

hal::ConsoleStream Application::reply_error(std::string_view verb, Status status) {
  hal::ConsoleStream out(*reply_port_);
  out << "error " << hal::Escaped{verb} << " " << wiper::to_string(status) << " ";
  return out;
}

void Application::handle(const ConsoleCommand& command) {
  const std::string_view verb = command.verb;
  if (verb == "status") {
    command_status();
  } else if (verb == "teach") {
    command_teach();
  } else if (verb == "learn") {
    command_learn(command);
  } else if (verb == "use") {
    command_use(command);
  } else if (verb == "forget") {
    command_forget(command);
  } else if (verb == "list") {
    command_list();
  } else if (verb == "table") {
    command_table(command);
  } else if (verb == "keepout") {
    command_keep_out(command);
  } else if (verb == "tool") {
    command_tool(command);
  } else if (verb == "stall") {
    command_stall(command);
  } else if (verb == "frame") {
    command_frame(command);
  } else if (verb == "force") {
    command_force(command);
  } else if (verb == "speed") {
    command_speed(command);
  } else if (verb == "plan") {
    command_plan(command);
  } else if (verb == "wipe") {
    command_wipe(command);
  } else if (verb == "resume") {
    command_resume();
  } else if (verb == "rewipe") {
    command_rewipe();
  } else if (verb == "stop") {
    command_stop();
  } else if (verb == "reset") {
    command_reset();
  } else if (verb == "save") {
    command_save();
  } else if (verb == "erase") {
    command_erase();
  } else if (verb == "pace") {
    const bool lockstep = command.count == 1 && command.arguments[0] == "lockstep";
    if (!lockstep && !(command.count == 1 && command.arguments[0] == "interrupt")) {
      reply_error("pace", Status::malformed_input) << "pace lockstep|interrupt\n";
    } else {
      lockstep_.store(lockstep);
      hal::ConsoleStream(*reply_port_)
          << "ok pace " << (lockstep ? "lockstep" : "interrupt") << "\n";
    }
  } else if (verb == "exit") {
    exit_requested_ = true;
    hal::ConsoleStream(*reply_port_) << "ok exit\n";
  } else {
    reply_error(verb, Status::invalid_state) << "unknown command (see docs/commands.md)\n";
  }
}

void Application::command_status() {
  hal::ConsoleStream out(*reply_port_);
  out << "ok status state=" << to_string(state_.load())
      << " link=" << hal::bus::to_string(link_state_.load()) << " ticks=" << counters_.ticks.load()
      << " overruns=" << counters_.overruns.load() << " missed=" << counters_.bus_missed.load()
      << " primitive=" << (has_primitive_ ? 1 : 0) << " plan=" << plan_.copies.size()
      << " periods=" << periods_.load() << " phase=" << hal::Decimal{phase_.load(), 4}
      << " tool=" << hal::Decimal{tool_x_.load(), 5} << "," << hal::Decimal{tool_y_.load(), 5}
      << " tool_m=" << hal::Decimal{table_.tool_radius_m, 4} << " ";
  print_settings(out, settings_);
  out << " time_us=" << time_us_.load() << " tick_max_ns=" << counters_.tick_max_ns.load()
      << " tick_max_execute_ns=" << counters_.tick_max_execute_ns.load()
      << " tick_max_at_us=" << counters_.tick_max_at_us.load()
      << " tick_max_cycles=" << counters_.tick_max_cycles.load() << " tick_parts_ns=";
  // Word-sized figures the tick writes: each is read whole (a diagnostic, not a control input).
  const LoopProfile& parts = loop_.profile();
  for (std::size_t p = 0; p < parts.worst.size(); ++p) {
    out << (p > 0 ? "," : "") << parts.worst[p];
  }
  out << " tick_worst_parts_ns=";
  for (std::size_t p = 0; p < parts.of_worst_tick.size(); ++p) {
    out << (p > 0 ? "," : "") << parts.of_worst_tick[p];
  }
  out << " next_copy=" << next_copy_.load() << " progress_writes=" << progress_writes_
      << " stroke=" << stroke_in_use() << " strokes=" << records_.strokes().strokes.size() << "\n";
}

void Application::command_teach() {
  const AppState now = state_.load();
  if ((now != AppState::idle && now != AppState::done) || !controller_started_.load()) {
    reply_error("teach", Status::invalid_state) << "teach from idle or done with the link active\n";
    return;
  }
  use_workspace(WorkspaceUse::teaching);
  recorder().clear();
  request_.store(Request::teach);
  hal::ConsoleStream(*reply_port_) << "ok teach\n";
}

void Application::command_table(const ConsoleCommand& command) {
  if (state_.load() == AppState::plan) {
    reply_error("table", Status::invalid_state) << "not while planning\n";
    return;
  }
  TableRequest::Outline outline;
  Status parsed = parse_polygon(command.args(), outline);
  if (parsed == Status::ok) {
    parsed = Polygon<float, kMaxOutlineVertices>::create(outline.span()).status();
  }
  if (parsed != Status::ok) {
    reply_error("table", parsed) << "needs 3 to " << kMaxOutlineVertices
                                 << " vertices x,y (metres, table plane) of a simple polygon\n";
    return;
  }
  table_.outline = outline;
  table_.keep_outs.clear();
  wiped_.invalidate();  // the record is of the table it was planned on
  hal::ConsoleStream(*reply_port_) << "ok table vertices=" << table_.outline.size() << "\n";
}

void Application::command_keep_out(const ConsoleCommand& command) {
  if (state_.load() == AppState::plan) {
    reply_error("keepout", Status::invalid_state) << "not while planning\n";
    return;
  }
  if (table_.outline.size() < 3) {
    reply_error("keepout", Status::empty_input) << "send the table first (it clears keep-outs)\n";
    return;
  }
  TableRequest::Polygon polygon;
  Status status = parse_polygon(command.args(), polygon);
  if (status == Status::ok) {
    const auto keep_out = Polygon<float, kMaxKeepOutVertices>::create(polygon.span());
    const auto outline = Polygon<float, kMaxOutlineVertices>::create(table_.outline.span());
    status = keep_out.ok() ? outline.status() : keep_out.status();
    if (status == Status::ok && !outline->touches_polygon(keep_out->vertices())) {
      status = Status::outside_region;
    }
  }
  if (status == Status::ok) {
    status = table_.keep_outs.push_back(polygon);
  }
  if (status != Status::ok) {
    reply_error("keepout", status) << "needs 3 to " << kMaxKeepOutVertices
                                   << " vertices x,y of a simple polygon that touches the table; "
                                      "at most "
                                   << kMaxKeepOuts << " keep-outs\n";
    return;
  }
  wiped_.invalidate();
  hal::ConsoleStream(*reply_port_) << "ok keepout count=" << table_.keep_outs.size() << "\n";
}

void Application::command_tool(const ConsoleCommand& command) {
  if (state_.load() == AppState::plan) {
    reply_error("tool", Status::invalid_state) << "not while planning\n";
    return;
  }
  float radius = 0.0f;
  const Status parsed = parse_one_number_within(command, 0.0f, kMaxToolRadiusM, radius);
  if (parsed != Status::ok) {
    reply_error("tool", parsed) << "tool R: the contact radius, 0 to "
                                << hal::Decimal{kMaxToolRadiusM, 2} << " m\n";
    return;
  }
  // The next plan's footprint: what the tool's disc sweeps (0: the tool point's hull), kept
  // with the settings. The record of the last wipe was made with the old one.
  BoardSettings next = settings_;
  next.tool_m = radius;
  if (adopt_settings("tool", next, *reach_) != Status::ok) {
    return;
  }
  wiped_.invalidate();
  hal::ConsoleStream(*reply_port_) << "ok tool tool_m=" << hal::Decimal{radius, 4} << "\n";
}

void Application::command_plan(const ConsoleCommand& command) {
  const AppState now = state_.load();
  if (now != AppState::idle && now != AppState::done) {
    reply_error("plan", Status::invalid_state) << "plan from idle or done\n";
    return;
  }
  if (!has_primitive_) {
    reply_error("plan", Status::no_record)
        << "no stroke in use: teach and learn one, or use NAME (list)\n";
    return;
  }
  if (table_.outline.size() < 3) {
    reply_error("plan", Status::empty_input) << "send the table first\n";
    return;
  }
  std::uint32_t seed = 1;
  std::uint32_t iterations = 0;  // none given: the search ends itself (or on the time budget)
  if ((command.count > 0 && parse_unsigned(command.arguments[0], seed) != Status::ok) ||
      (command.count > 1 &&
       (parse_unsigned(command.arguments[1], iterations) != Status::ok || iterations == 0))) {
    reply_error("plan", Status::malformed_input) << "plan [SEED] [ITERATIONS]\n";
    return;
  }
  table_.seed = seed;
  table_.iterations = iterations > 0 ? iterations : kUnboundedIterations;
  rewipe_requested_ = false;  // (a re-wipe a fault cut short before it ran is not this plan)
  (void)transition(now, AppState::plan);
  hal::ConsoleStream(*reply_port_) << "ok plan\n";
}

bool Application::may_start_wipe(std::string_view verb) {
  const AppState now = state_.load();
  if ((now != AppState::idle && now != AppState::done) || !controller_started_.load()) {
    reply_error(verb, Status::invalid_state)
        << hal::Escaped{verb} << " from idle or done with the link active\n";
    return false;
  }
  if (!has_primitive_ || !has_plan_) {
    reply_error(verb, Status::no_record) << "learn a stroke and plan a table first\n";
    return false;
  }
  if (request_.load() != Request::none) {
    // The tick may take that request at any moment: the plan it would start stays as it is.
    reply_error(verb, Status::invalid_state) << "a request is still pending\n";
    return false;
  }
  return true;
}

void Application::command_wipe(const ConsoleCommand& /*command*/) {
  if (!may_start_wipe("wipe")) {
    return;
  }
  const Result<float> period_s = start_wipe();
  if (!period_s.ok()) {
    reply_error("wipe", period_s.status()) << "the plan cannot be executed\n";
    return;
  }
  hal::ConsoleStream(*reply_port_) << "ok wipe copies=" << plan_.copies.size()
                                   << " period_s=" << hal::Decimal{*period_s, 5} << "\n";
}

void Application::command_resume() {
  if (!may_start_wipe("resume")) {
    return;
  }
  const std::uint16_t first = next_copy_.load();
  if (first >= plan_.copies.size()) {
    reply_error("resume", Status::empty_input)
        << "every copy of the plan is wiped (wipe starts it again)\n";
    return;
  }
  const Result<float> period_s = start_wipe(first);
  if (!period_s.ok()) {
    reply_error("resume", period_s.status()) << "the plan cannot be executed\n";
    return;
  }
  hal::ConsoleStream(*reply_port_)
      << "ok resume from_copy=" << first << " copies=" << plan_.copies.size()
      << " period_s=" << hal::Decimal{*period_s, 5} << "\n";
}

Result<float> Application::start_wipe(std::uint16_t first_copy) {
  // Prepared here, in the background, so the tick only starts it; the tick reads it only once
  // the request is in (and not again before another wipe).
  TrajectoryGeneratorParameters<float> generator;
  const float period_s = running_period_s();
  generator.oscillator.step = 0.001f / period_s;
  WIPER_TRY(execution_plan_.prepare(primitive_.models, generator, plan_.copies.span(),
                                    plan_.via.span(), primitive_.anchor()));
  execution_first_copy_ = first_copy;
  next_copy_.store(first_copy);
  if (saved_progress_ && saved_progress_->plan_fingerprint == plan_fingerprint_ &&
      saved_progress_->next_copy > first_copy) {
    save_progress();  // flash never claims more than is wiped (a power cut keeps no RAM)
  }
  request_.store(Request::execute);
  return period_s;
}

void Application::command_rewipe() {
  const AppState now = state_.load();
  if ((now != AppState::idle && now != AppState::done) || !controller_started_.load()) {
    reply_error("rewipe", Status::invalid_state)
        << "rewipe from idle or done with the link active\n";
    return;
  }
  if (!has_primitive_ || !has_plan_ || !wiped_.valid()) {
    reply_error("rewipe", Status::no_record)
        << "no record of a wipe with a tool since the plan (tool R, plan, wipe)\n";
    return;
  }
  if (wiped_.missed_samples() == 0) {
    reply_error("rewipe", Status::empty_input) << "the record shows nothing missed\n";
    return;
  }
  if (request_.load() != Request::none) {
    reply_error("rewipe", Status::invalid_state) << "a request is still pending\n";
    return;
  }
  if (!transition(now, AppState::plan)) {  // the tick changed the state meanwhile (a fault)
    reply_error("rewipe", Status::invalid_state) << "the state changed; try again\n";
    return;
  }
  rewipe_requested_ = true;  // (the background reads it only in PLAN, after this returns)
  hal::ConsoleStream(*reply_port_)
      << "ok rewipe missed_samples=" << wiped_.missed_samples()
      << " wanted_samples=" << wiped_.wanted_samples()
      << " swept_coverage=" << hal::Decimal{wiped_.swept_coverage(), 5} << "\n";
}

void Application::command_stall(const ConsoleCommand& command) {
  float seconds = 0.0f;
  const Status parsed = parse_one_number_within(command, 0.001f, kMaxStallS, seconds);
  if (parsed != Status::ok) {
    reply_error("stall", parsed)
        << "stall S: seconds the phase may stay braked in a wipe, 0.001 to "
        << hal::Decimal{kMaxStallS, 4} << "\n";
    return;
  }
  const auto ticks = static_cast<std::uint32_t>(std::lround(seconds * 1000.0f));
  stall_limit_ticks_.store(ticks);
  hal::ConsoleStream(*reply_port_)
      << "ok stall stall_s=" << hal::Decimal{static_cast<float>(ticks) / 1000.0f, 6} << "\n";
}

void Application::command_stop() {
  request_.store(Request::hold);
  hal::ConsoleStream(*reply_port_) << "ok stop\n";
}

void Application::command_reset() {
  if (state_.load() != AppState::fault) {
    reply_error("reset", Status::invalid_state) << "only a fault is reset\n";
    return;
  }
  request_.store(Request::fault_reset);
  hal::ConsoleStream(*reply_port_) << "ok reset\n";
}

void Application::command_save() {
  if (!records_.available()) {
    reply_error("save", Status::invalid_state) << "this board has no storage\n";
    return;
  }
  save_primitive();
  save_plan();
  hal::ConsoleStream(*reply_port_) << "ok save\n";
}

void Application::command_erase() {
  if (!records_.available()) {
    reply_error("erase", Status::invalid_state) << "this board has no storage\n";
    return;
  }
  const Status erased = records_.erase();
  saved_progress_.reset();
  if (erased != Status::ok) {
    reply_error("erase", erased) << "the flash refused\n";
    return;
  }
  hal::ConsoleStream(*reply_port_) << "ok erase\n";
}

}  // namespace wiper::firmware

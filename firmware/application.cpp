#include "application.hpp"

#include <memory>

#include "algo/control/arm_models.hpp"

namespace wiper::firmware {
namespace {

using hal::bus::LinkState;

// The table frame until the bench sets another: the middle of the LWR4's comfortable band with
// the tool down (as `wipe sim` places tables); plane x across in front of the arm (base −y),
// plane y away from it (base x).
const Eigen::Vector3f kTableOrigin(0.58f, 0.0f, 0.25f);
const Eigen::Vector3f kTableNormal(0.0f, 0.0f, 1.0f);
const Eigen::Vector3f kTableAcross(0.0f, -1.0f, 0.0f);

std::size_t round_up(std::size_t bytes, std::size_t unit) {
  return (bytes + unit - 1) / unit * unit;
}

Eigen::Matrix<float, 7, 1> vector_of(const std::array<float, hal::bus::kJoints>& a) {
  return Eigen::Map<const Eigen::Matrix<float, 7, 1>>(a.data());
}

}  // namespace

const char* to_string(AppState state) {
  switch (state) {
    case AppState::idle:
      return "idle";
    case AppState::teach:
      return "teach";
    case AppState::learn:
      return "learn";
    case AppState::plan:
      return "plan";
    case AppState::execute:
      return "execute";
    case AppState::done:
      return "done";
    case AppState::fault:
      return "fault";
  }
  return "unknown";
}

Status Application::init(const Ports& ports) {
  if (ports.bus == nullptr || ports.commands == nullptr) {
    return Status::invalid_state;
  }
  Result<Controller::Dynamics> dynamics = Controller::Dynamics::create(
      arm_models::kuka_lwr4<float>(), arm_models::kuka_lwr4_inertia<float>());
  WIPER_TRY(dynamics.status());
  WIPER_TRY(dynamics->set_rotor_inertia(arm_models::drive_rotor_inertia<float>()));
  const Result<TableFrame<float>> table =
      TableFrame<float>::create(kTableOrigin, kTableNormal, kTableAcross);
  WIPER_TRY(table.status());
  ImpedanceParameters<float> parameters;
  parameters.execute.normal_force_n = force_n_;
  WIPER_TRY(controller_.configure(dynamics.value(), table.value(), parameters));
  ReachLimits<float> reach_limits;
  reach_limits.joint_margin_rad = parameters.joint_limit_zone_rad;
  const Result<TablePlanner::Reach> reach =
      TablePlanner::Reach::create(dynamics->chain(), table.value(), parameters.tool_length_m,
                                  arm_models::kuka_lwr4_tool_down<float>(), reach_limits);
  WIPER_TRY(reach.status());
  reach_.emplace(reach.value());
  bus_.emplace(*ports.bus, hal::bus::FramedJointBus::Streams{},
               hal::bus::JointLimits::uniform(2147483647, 2147483647, 200000));
  reader_.emplace(*ports.commands);
  reply_port_.emplace(*ports.commands);
  if (ports.storage != nullptr) {
    const std::size_t sector = ports.storage->sector_bytes();
    const std::size_t primitive_slot = round_up(kPrimitivePayloadMax + 64, sector);
    const std::size_t plan_slot = round_up(kPlanPayloadMax + 64, sector);
    Result<hal::RecordStore> primitive_store = hal::RecordStore::create(
        *ports.storage, 0, primitive_slot, kPrimitiveRecordKind, kPrimitiveRecordVersion);
    Result<hal::RecordStore> plan_store = hal::RecordStore::create(
        *ports.storage, 2 * primitive_slot, plan_slot, kPlanRecordKind, kPlanRecordVersion);
    WIPER_TRY(primitive_store.status());
    WIPER_TRY(plan_store.status());
    primitive_store_.emplace(primitive_store.value());
    plan_store_.emplace(plan_store.value());
    load_records();
  }
  hal::ConsoleStream(*reply_port_) << "event ready primitive=" << (has_primitive_ ? 1 : 0)
                                   << " plan=" << plan_.copies.size() << "\n";
  return Status::ok;
}

void Application::enter_fault() {
  state_.store(AppState::fault);
  controller_started_.store(false);
  setpoint_synced_ = false;
}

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
  const bool answered = answer_pending_ || bus_->receive(joints_) == hal::bus::Reception::accepted;
  answer_pending_ = false;
  if (!answered) {
    counters_.bus_missed.fetch_add(1);
  }
  const Request request = request_.exchange(Request::none);
  hal::bus::LinkInputs in;
  in.answered = answered;
  in.enable_request = request != Request::fault_reset;
  in.fault_reset = request == Request::fault_reset;
  in.hold_request = hold_requested_;
  in.setpoint_synced = setpoint_synced_;
  const hal::bus::LinkOutputs link = link_.step(in);
  link_state_.store(link.state);
  if (request == Request::fault_reset && link.state != LinkState::fault) {
    hold_requested_ = false;
    consecutive_overruns_ = 0;
    (void)transition(AppState::fault, AppState::idle);
  }

  hal::bus::JointCommand command;
  command.mode = link.mode;
  command.enable_request = in.enable_request;
  command.fault_reset = in.fault_reset;
  const Controller::Vector q = vector_of(joints_.position_rad);
  if (link.state == LinkState::fault) {
    if (state_.load() != AppState::fault) {
      enter_fault();
    }
  } else if (link.state != LinkState::active) {
    // Not commanding torque: keep the controller on the measured pose, so that ACTIVE resumes
    // without a jump (the link's set-point sync). A wipe in progress is abandoned.
    controller_started_.store(false);
    setpoint_synced_ =
        answered && controller_.start(q, vector_of(joints_.applied_torque_nm)) == Status::ok;
    if (state_.load() == AppState::execute || state_.load() == AppState::teach) {
      state_.store(AppState::idle);
    }
  } else {
    if (!controller_started_.load()) {
      controller_started_.store(controller_.start(q, vector_of(joints_.applied_torque_nm)) ==
                                Status::ok);
    }
    const AppState now = state_.load();
    Status applied = Status::ok;
    switch (request) {
      case Request::teach:
        applied = controller_.teach();
        if (applied == Status::ok) {
          state_.store(AppState::teach);
        }
        break;
      case Request::stop_teaching:
        applied = controller_.hold();
        recorder().finish();
        state_.store(AppState::learn);
        break;
      case Request::hold:
        applied = controller_.hold();
        if (now == AppState::teach || now == AppState::execute || now == AppState::done) {
          state_.store(AppState::idle);
        }
        break;
      case Request::execute:
        applied = start_execution();
        if (applied == Status::ok) {
          periods_.store(0);
          in_stroke_ = false;
          state_.store(AppState::execute);
        }
        break;
      default:
        break;
    }
    if (applied != Status::ok) {
      request_error_.store(applied);
    }
    const Result<Controller::Tick> tick = controller_.tick(q, vector_of(joints_.velocity_rad_s));
    if (!tick.ok()) {
      counters_.law_errors.fetch_add(1);
      enter_fault();  // torque off below; the joints brake (the bus rules)
    } else {
      last_tick_ = tick.value();
      tool_x_.store(last_tick_.tool_plane.x());
      tool_y_.store(last_tick_.tool_plane.y());
      phase_.store(last_tick_.phase);
      const float limit = static_cast<float>(link.torque_limit_mnm) * 1e-3f;
      for (std::size_t j = 0; j < hal::bus::kJoints; ++j) {
        const float torque = last_tick_.torque(static_cast<Eigen::Index>(j));
        // The link's ramp after enable is a documented envelope, not a hidden clamp.
        command.torque_nm[j] = std::fmax(-limit, std::fmin(limit, torque));
      }
      if (state_.load() == AppState::teach) {
        (void)recorder().add(last_tick_.tool_plane.x(), last_tick_.tool_plane.y());
      }
      if (state_.load() == AppState::execute) {
        const bool stroke = last_tick_.execution == ExecutionState::stroke;
        if (stroke && !in_stroke_) {
          stroke_begin_us_ = time_us_.load();
        }
        in_stroke_ = stroke;
        if (last_tick_.wrapped) {
          wrap_time_us_.store(time_us_.load());
          wrap_begin_us_.store(stroke_begin_us_);
          stroke_begin_us_ = time_us_.load();  // a copy's next period, if it has one
          wrap_copy_.store(last_tick_.placement);
          periods_.fetch_add(1);
        }
        if (last_tick_.execution == ExecutionState::done) {
          (void)controller_.hold();
          (void)transition(AppState::execute, AppState::done);
        }
      }
    }
  }
  if (command.mode != hal::bus::CommandMode::torque || state_.load() == AppState::fault) {
    command.torque_nm = {};
    if (state_.load() == AppState::fault) {
      command.mode = hal::bus::CommandMode::torque_off;
    }
  }
  (void)bus_->send(command, time_us_.load());
  time_us_.fetch_add(1000);
  // After the command is out: Λ(q) changes slowly, so the damping follows every 10 ticks.
  if (controller_started_.load() && controller_.damping_due()) {
    (void)controller_.redesign_damping();
  }
}

void Application::note_tick_duration(std::uint64_t ns) {
  const auto clipped = static_cast<std::uint32_t>(ns < 0xFFFFFFFFu ? ns : 0xFFFFFFFFu);
  if (clipped > counters_.tick_max_ns.load()) {
    counters_.tick_max_ns.store(clipped);
  }
  if (state_.load() == AppState::execute && clipped > counters_.tick_max_execute_ns.load()) {
    counters_.tick_max_execute_ns.store(clipped);
  }
}

bool Application::background_pending() {
  const AppState now = state_.load();
  return now == AppState::learn || now == AppState::plan || reader_->has_pending() ||
         request_error_.load() != Status::ok || now != reported_state_ ||
         periods_.load() != reported_periods_;
}

bool Application::poll_answer() {
  if (!answer_pending_) {
    hal::bus::JointState state;
    if (bus_->receive(state) == hal::bus::Reception::accepted) {
      joints_ = state;
      answer_pending_ = true;
    }
  }
  return answer_pending_;
}

Status Application::start_execution() {
  return controller_.execute(primitive_.models, generator_, plan_.copies.span(), plan_.via.span(),
                             primitive_.anchor());
}

void Application::use_workspace(WorkspaceUse use) {
  if (workspace_use_ == use) {
    return;
  }
  if (workspace_use_ == WorkspaceUse::teaching) {
    std::destroy_at(&workspace_.teaching);
  } else if (workspace_use_ == WorkspaceUse::planning) {
    std::destroy_at(&workspace_.planner);
  }
  if (use == WorkspaceUse::teaching) {
    std::construct_at(&workspace_.teaching);
  } else if (use == WorkspaceUse::planning) {
    std::construct_at(&workspace_.planner);
  }
  workspace_use_ = use;
}

void Application::report_changes() {
  hal::ConsoleStream out(*reply_port_);
  const Status error = request_error_.exchange(Status::ok);
  if (error != Status::ok) {
    out << "event error " << wiper::to_string(error) << "\n";
  }
  const std::uint32_t periods = periods_.load();
  if (periods != reported_periods_) {
    if (periods > reported_periods_) {
      out << "event wrap periods=" << periods << " copy=" << wrap_copy_.load()
          << " time_us=" << wrap_time_us_.load() << " begin_us=" << wrap_begin_us_.load() << "\n";
    }
    reported_periods_ = periods;
  }
  const AppState now = state_.load();
  if (now != reported_state_) {
    out << "event state " << to_string(now);
    if (now == AppState::done) {
      out << " periods=" << periods_.load();
    }
    out << "\n";
    reported_state_ = now;
  }
}

void Application::background() {
  report_changes();
  const AppState now = state_.load();
  if (now == AppState::learn && workspace_use_ == WorkspaceUse::teaching) {
    run_learning();
    return;
  }
  if (now == AppState::plan) {
    run_planning();
    return;
  }
  ConsoleCommand command;
  const Status polled = reader_->poll(command);
  if (polled == Status::ok) {
    handle(command);
  } else if (polled == Status::over_capacity) {
    reply_error("line", polled, "longer than 1024 bytes or more than 66 arguments");
  }
}

void Application::run_learning() {
  Recorder& rec = recorder();
  Primitive learnt;
  const Result<LearnReport> report =
      workspace_.teaching.learner.learn(rec.t(), rec.x(), rec.y(), kernels_, learnt);
  hal::ConsoleStream out(*reply_port_);
  if (report.ok()) {
    primitive_ = learnt;
    has_primitive_ = true;
    has_plan_ = false;  // a plan is for the stroke it was made with
    plan_.copies.clear();
    plan_.via.clear();
    out << "event learned period_s=" << hal::Decimal{primitive_.period_s, 5}
        << " nrms=" << hal::Decimal{primitive_.nrms, 4} << " cycles=" << report->period.cycles
        << " kernels=" << report->kernels << " hull=" << primitive_.hull.size()
        << " samples=" << rec.size() << "\n";
    save_records();
  } else {
    out << "event error learn " << wiper::to_string(report.status()) << "\n";
  }
  (void)transition(AppState::learn, AppState::idle);
}

void Application::run_planning() {
  use_workspace(WorkspaceUse::planning);
  const Point2<float> start(tool_x_.load(), tool_y_.load());
  // The tick does not read the plan outside EXECUTE: the planner writes it in place (and
  // only on success).
  const Result<TablePlanReport> report =
      workspace_.planner.plan(table_, primitive_, start, *reach_, plan_);
  hal::ConsoleStream out(*reply_port_);
  if (report.ok()) {
    has_plan_ = true;
    const PlanMetrics& m = report->metrics;
    out << "event planned copies=" << plan_.copies.size()
        << " coverage=" << hal::Decimal{m.coverage, 5}
        << " required_coverage=" << hal::Decimal{m.required_coverage, 5}
        << " overlap=" << hal::Decimal{m.overlap, 4} << " spill=" << hal::Decimal{m.spill, 4}
        << " path_m=" << hal::Decimal{m.path_length_m, 4} << " via=" << plan_.via.size()
        << " raster=" << report->columns << "x" << report->rows
        << " cell_m=" << hal::Decimal{report->cell_m, 4}
        << " unreachable=" << hal::Decimal{report->unreachable, 4} << "\n";
    save_records();
  } else if (report.status() == Status::unreachable) {
    // Beyond the arm, or too near a joint limit or a singularity (ReachLimits).
    const Point2<float>& at = workspace_.planner.unreachable_at();
    out << "event error plan unreachable at=" << hal::Decimal{at.x(), 4} << ","
        << hal::Decimal{at.y(), 4} << "\n";
  } else {
    out << "event error plan " << wiper::to_string(report.status()) << "\n";
  }
  (void)transition(AppState::plan, AppState::idle);
}

void Application::reply_error(std::string_view verb, Status status, std::string_view why) {
  hal::ConsoleStream(*reply_port_)
      << "error " << verb << " " << wiper::to_string(status) << " " << why << "\n";
}

void Application::handle(const ConsoleCommand& command) {
  const std::string_view verb = command.verb;
  if (verb == "status") {
    command_status();
  } else if (verb == "teach") {
    command_teach();
  } else if (verb == "learn") {
    command_learn(command);
  } else if (verb == "table") {
    command_table(command);
  } else if (verb == "keepout") {
    command_keep_out(command);
  } else if (verb == "plan") {
    command_plan(command);
  } else if (verb == "wipe") {
    command_wipe(command);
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
      reply_error("pace", Status::degenerate_input, "pace lockstep|interrupt");
    } else {
      lockstep_.store(lockstep);
      hal::ConsoleStream(*reply_port_)
          << "ok pace " << (lockstep ? "lockstep" : "interrupt") << "\n";
    }
  } else if (verb == "exit") {
    exit_requested_ = true;
    hal::ConsoleStream(*reply_port_) << "ok exit\n";
  } else {
    reply_error(verb, Status::invalid_state, "unknown command (see docs/commands.md)");
  }
}

void Application::command_status() {
  hal::ConsoleStream(*reply_port_)
      << "ok status state=" << to_string(state_.load())
      << " link=" << hal::bus::to_string(link_state_.load()) << " ticks=" << counters_.ticks.load()
      << " overruns=" << counters_.overruns.load() << " missed=" << counters_.bus_missed.load()
      << " primitive=" << (has_primitive_ ? 1 : 0) << " plan=" << plan_.copies.size()
      << " periods=" << periods_.load() << " phase=" << hal::Decimal{phase_.load(), 4}
      << " tool=" << hal::Decimal{tool_x_.load(), 5} << "," << hal::Decimal{tool_y_.load(), 5}
      << " time_us=" << time_us_.load() << " tick_max_ns=" << counters_.tick_max_ns.load()
      << " tick_max_execute_ns=" << counters_.tick_max_execute_ns.load() << "\n";
}

void Application::command_teach() {
  const AppState now = state_.load();
  if ((now != AppState::idle && now != AppState::done) || !controller_started_.load()) {
    reply_error("teach", Status::invalid_state, "teach from idle or done with the link active");
    return;
  }
  use_workspace(WorkspaceUse::teaching);
  recorder().clear();
  request_.store(Request::teach);
  hal::ConsoleStream(*reply_port_) << "ok teach\n";
}

void Application::command_learn(const ConsoleCommand& command) {
  if (state_.load() != AppState::teach) {
    reply_error("learn", Status::invalid_state, "learn ends a teach");
    return;
  }
  std::uint32_t kernels = 25;
  if (command.count > 0) {
    const Status parsed = parse_unsigned(command.arguments[0], kernels);
    if (parsed != Status::ok || kernels < 1 || kernels > kMaxKernels) {
      reply_error("learn", parsed != Status::ok ? parsed : Status::out_of_range,
                  "kernels must be 1 to 25");
      return;
    }
  }
  kernels_ = kernels;
  request_.store(Request::stop_teaching);
  hal::ConsoleStream(*reply_port_) << "ok learn\n";
}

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

}  // namespace

void Application::command_table(const ConsoleCommand& command) {
  if (state_.load() == AppState::plan) {
    reply_error("table", Status::invalid_state, "not while planning");
    return;
  }
  const Status parsed = parse_polygon(command.args(), table_.outline);
  if (parsed != Status::ok) {
    reply_error("table", parsed, "needs 3 to 16 vertices x,y (metres, table plane)");
    return;
  }
  table_.keep_outs.clear();
  hal::ConsoleStream(*reply_port_) << "ok table vertices=" << table_.outline.size() << "\n";
}

void Application::command_keep_out(const ConsoleCommand& command) {
  if (state_.load() == AppState::plan) {
    reply_error("keepout", Status::invalid_state, "not while planning");
    return;
  }
  TableRequest::Polygon polygon;
  Status status = parse_polygon(command.args(), polygon);
  if (status == Status::ok) {
    status = table_.keep_outs.push_back(polygon);
  }
  if (status != Status::ok) {
    reply_error("keepout", status, "needs 3 to 16 vertices x,y; at most 2 keep-outs");
    return;
  }
  hal::ConsoleStream(*reply_port_) << "ok keepout count=" << table_.keep_outs.size() << "\n";
}

void Application::command_plan(const ConsoleCommand& command) {
  const AppState now = state_.load();
  if (now != AppState::idle && now != AppState::done) {
    reply_error("plan", Status::invalid_state, "plan from idle or done");
    return;
  }
  if (!has_primitive_) {
    reply_error("plan", Status::no_record, "teach and learn a stroke first");
    return;
  }
  if (table_.outline.size() < 3) {
    reply_error("plan", Status::empty_input, "send the table first");
    return;
  }
  std::uint32_t seed = 1;
  std::uint32_t iterations = 300000;
  if ((command.count > 0 && parse_unsigned(command.arguments[0], seed) != Status::ok) ||
      (command.count > 1 &&
       (parse_unsigned(command.arguments[1], iterations) != Status::ok || iterations == 0))) {
    reply_error("plan", Status::degenerate_input, "plan [SEED] [ITERATIONS]");
    return;
  }
  table_.seed = seed;
  table_.iterations = iterations;
  (void)transition(now, AppState::plan);
  hal::ConsoleStream(*reply_port_) << "ok plan\n";
}

void Application::command_wipe(const ConsoleCommand& /*command*/) {
  const AppState now = state_.load();
  if ((now != AppState::idle && now != AppState::done) || !controller_started_.load()) {
    reply_error("wipe", Status::invalid_state, "wipe from idle or done with the link active");
    return;
  }
  if (!has_primitive_ || !has_plan_) {
    reply_error("wipe", Status::no_record, "learn a stroke and plan a table first");
    return;
  }
  float scale_max = 0.0f;
  for (const ExecutionCopy<float>& copy : plan_.copies) {
    scale_max = std::fmax(scale_max, copy.scale);
  }
  generator_ = TrajectoryGeneratorParameters<float>{};
  const float period_s = Controller::Executor::period_within_speed_limit(
      primitive_.models, primitive_.period_s, scale_max, generator_.filter.max_speed);
  generator_.oscillator.step = 0.001f / period_s;
  request_.store(Request::execute);
  hal::ConsoleStream(*reply_port_) << "ok wipe copies=" << plan_.copies.size()
                                   << " period_s=" << hal::Decimal{period_s, 5} << "\n";
}

void Application::command_stop() {
  request_.store(Request::hold);
  hal::ConsoleStream(*reply_port_) << "ok stop\n";
}

void Application::command_reset() {
  if (state_.load() != AppState::fault) {
    reply_error("reset", Status::invalid_state, "only a fault is reset");
    return;
  }
  request_.store(Request::fault_reset);
  hal::ConsoleStream(*reply_port_) << "ok reset\n";
}

void Application::save_records() {
  if (!primitive_store_ || !plan_store_) {
    return;
  }
  hal::ConsoleStream out(*reply_port_);
  if (has_primitive_) {
    const Result<std::size_t> n = encode(primitive_, record_buffer_);
    const Status saved =
        n.ok() ? primitive_store_->save(std::span(record_buffer_).first(*n)).status() : n.status();
    if (saved != Status::ok) {
      out << "event error save-primitive " << wiper::to_string(saved) << "\n";
    }
  }
  if (has_plan_) {
    const Result<std::size_t> n = encode(plan_, record_buffer_);
    const Status saved =
        n.ok() ? plan_store_->save(std::span(record_buffer_).first(*n)).status() : n.status();
    if (saved != Status::ok) {
      out << "event error save-plan " << wiper::to_string(saved) << "\n";
    }
  }
}

void Application::load_records() {
  const Result<hal::StoredRecord> primitive = primitive_store_->load(record_buffer_);
  if (primitive.ok() &&
      decode(std::span(record_buffer_).first(primitive->payload_bytes), primitive_) == Status::ok) {
    has_primitive_ = true;
  }
  const Result<hal::StoredRecord> plan = plan_store_->load(record_buffer_);
  if (has_primitive_ && plan.ok() &&
      decode(std::span(record_buffer_).first(plan->payload_bytes), plan_) == Status::ok) {
    has_plan_ = true;
  }
}

void Application::command_save() {
  if (!primitive_store_) {
    reply_error("save", Status::invalid_state, "this board has no storage");
    return;
  }
  save_records();
  hal::ConsoleStream(*reply_port_) << "ok save\n";
}

void Application::command_erase() {
  if (!primitive_store_) {
    reply_error("erase", Status::invalid_state, "this board has no storage");
    return;
  }
  const Status a = primitive_store_->erase();
  const Status b = plan_store_->erase();
  if (a != Status::ok || b != Status::ok) {
    reply_error("erase", a != Status::ok ? a : b, "the flash refused");
    return;
  }
  hal::ConsoleStream(*reply_port_) << "ok erase\n";
}

}  // namespace wiper::firmware

#include "application.hpp"

#include <memory>

#include "algo/control/lwr4_cell.hpp"
#include "algo/core/enum_names.hpp"

namespace wiper::firmware {
namespace {

using Cell = Lwr4Cell<float>;

}  // namespace

const char* to_string(AppState state) {
  static constexpr std::array<const char*, 7> kNames{"idle",    "teach", "learn", "plan",
                                                     "execute", "done",  "fault"};
  static_assert(kNames.size() == static_cast<std::size_t>(AppState::fault) + 1);
  return enum_name(state, kNames, "unknown");
}

Status Application::init(const Ports& ports) {
  if (ports.bus == nullptr || ports.commands == nullptr) {
    return Status::invalid_state;
  }
  // The cell (algo/control/lwr4_cell.hpp) on the bench's frame, with its force and tool, as
  // stored (the defaults: the cell's table, 10 N, no tool).
  if (ports.storage != nullptr) {
    WIPER_TRY(records_.open(*ports.storage));
    BoardSettings stored;
    if (records_.load(stored) == Status::ok) {
      settings_ = stored;
    }
  }
  const Result<Cell::Dynamics> dynamics = Cell::dynamics();
  WIPER_TRY(dynamics.status());
  const Result<TableFrame<float>> table = settings_.table();
  WIPER_TRY(table.status());  // (decode validated it)
  ImpedanceParameters<float> parameters;
  parameters.execute.normal_force_n = settings_.force_n;
  force_n_.store(settings_.force_n);
  table_.tool_radius_m = settings_.tool_m;
  WIPER_TRY(loop_.configure(dynamics.value(), *table, parameters));
  loop_.profile_with(ports.clock_ns);
  table_.clock_ns = ports.clock_ns;  // the planner's time budget
  table_.alive = ports.alive;
  const Result<TablePlanner::Reach> reach = cell_reach(*table);
  WIPER_TRY(reach.status());
  reach_.emplace(reach.value());
  link_.emplace(*ports.bus, ports.bus_session);
  reader_.emplace(*ports.commands);
  reply_port_.emplace(*ports.commands);
  retained_ = RetainedProgress(ports.retained);
  hal::ConsoleStream out(*reply_port_);
  if (records_.available()) {
    const Records::Loaded loaded = records_.load(primitive_, plan_);
    has_primitive_ = loaded.primitive;
    has_plan_ = loaded.plan;
    if (const StrokeSummary* used = records_.strokes().used(); used != nullptr) {
      primitive_name_ = used->name;
    }
    if (loaded.library != Status::ok) {  // (learning stays refused to save until `erase`)
      out << "event error load-library " << wiper::to_string(loaded.library) << "\n";
    }
  }
  restore_progress();
  out << "event ready primitive=" << (has_primitive_ ? 1 : 0) << " plan=" << plan_.copies.size()
      << " next_copy=" << next_copy_.load() << " progress=" << progress_source_
      << " stroke=" << stroke_in_use() << " strokes=" << records_.strokes().strokes.size() << "\n";
  return Status::ok;
}

// The reach check itself is cell_reach (firmware/cell_reach.cpp), built once for init and for
// the settings commands (its arm model, kinematics and inverse kinematics are most of a unit's
// compile time).
Result<TablePlanner::Reach> Application::reach_for(std::string_view verb,
                                                   const TableFrame<float>& table) {
  Result<TablePlanner::Reach> reach = cell_reach(table);
  if (!reach.ok()) {
    reply_error(verb, reach.status()) << "the arm model on this frame\n";
    return reach.status();
  }
  // The arm presses at the frame's origin, as a plan's copies must (ReachLimits).
  TablePlanner::Reach::Reach found;
  if (const Status at = reach->at(Point2<float>(0.0f, 0.0f), found); at != Status::ok) {
    reply_error(verb, at) << "the LWR4 cannot press on the surface at its origin\n";
    return at;
  }
  return reach;
}

void Application::plan_changed() {
  plan_fingerprint_ = fingerprint(plan_);
  next_copy_.store(0);
}

WipeProgress Application::progress() const {
  return {plan_fingerprint_, next_copy_.load(), static_cast<std::uint16_t>(plan_.copies.size())};
}

void Application::restore_progress() {
  plan_changed();
  if (records_.available()) {
    WipeProgress saved;
    if (records_.load(saved) == Status::ok) {
      saved_progress_ = saved;
    }
  }
  if (!has_plan_) {
    return;
  }
  // The newest first: RAM holds every copy completed; flash, the last stop or fault.
  const WipeProgress here = progress();
  WipeProgress retained;
  const bool in_ram = retained_.read(retained) == Status::ok;
  if (in_ram && retained.plan_fingerprint == here.plan_fingerprint &&
      retained.copies == here.copies) {
    next_copy_.store(retained.next_copy);
    progress_source_ = "ram";
  } else if (saved_progress_ && saved_progress_->plan_fingerprint == here.plan_fingerprint &&
             saved_progress_->copies == here.copies) {
    next_copy_.store(saved_progress_->next_copy);
    progress_source_ = "flash";
  }
  retained_progress_ = progress();
  retained_.write(retained_progress_);
}

void Application::keep_progress(AppState was, AppState now) {
  if (!has_plan_) {
    return;
  }
  const WipeProgress current = progress();
  if (current != retained_progress_) {
    retained_.write(current);
    retained_progress_ = current;
  }
  if (was == AppState::execute && (now == AppState::idle || now == AppState::fault)) {
    save_progress();  // stopped, stalled, or faulted: once per interruption
  }
}

void Application::save_progress() {
  const WipeProgress current = progress();
  if (!records_.available() || (saved_progress_ && *saved_progress_ == current)) {
    return;
  }
  const Status saved = records_.save(current);
  ++progress_writes_;
  if (saved != Status::ok) {
    hal::ConsoleStream(*reply_port_)
        << "event error save-progress " << wiper::to_string(saved) << "\n";
    saved_progress_.reset();  // unknown: the next save writes
    return;
  }
  saved_progress_ = current;
}

bool Application::background_pending() {
  const AppState now = state_.load();
  return now == AppState::learn || now == AppState::plan || reader_->has_pending() ||
         request_error_.load() != Status::ok || now != reported_state_ ||
         periods_.load() != reported_periods_;
}

void Application::deferred() {
  (void)loop_.background();
  mark_pressed();
}

void Application::mark_pressed() {
  // The tick may write the next point meanwhile (it preempts this): read until the sequence
  // number stands still around the point (a point missed so is 1 ms of path, 0.3 mm).
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::uint32_t sequence = pressed_sequence_.load();
    if (sequence == marked_sequence_.load()) {
      return;
    }
    const Point2<float> tool(pressed_x_.load(), pressed_y_.load());
    if (pressed_sequence_.load() == sequence) {
      wiped_.mark(tool);
      marked_sequence_.store(sequence);
      return;
    }
  }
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
  if (stalled_.exchange(false)) {
    out << "event error wipe stalled copy=" << stalled_copy_.load() << "\n";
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
  keep_progress(reported_state_, now);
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
  report_reconfiguration();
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
    reply_error("line", polled) << "longer than " << kMaxLineBytes << " bytes or more than "
                                << kMaxArguments << " arguments\n";
  }
}

void Application::run_learning() {
  Recorder& rec = recorder();
  rec.finish();  // the tick stopped adding in LEARN
  Primitive learnt;
  const Result<LearnReport> report =
      workspace_.teaching.learner.learn(rec.t(), rec.x(), rec.y(), kernels_, learnt);
  hal::ConsoleStream out(*reply_port_);
  if (report.ok()) {
    primitive_ = learnt;
    has_primitive_ = true;
    primitive_name_ = learn_name_;
    (void)drop_plan();  // a plan is for the stroke it was made with
    out << "event learned period_s=" << hal::Decimal{primitive_.period_s, 5}
        << " nrms=" << hal::Decimal{primitive_.nrms, 4} << " cycles=" << report->period.cycles
        << " kernels=" << report->kernels << " hull=" << primitive_.hull.size()
        << " samples=" << rec.size() << " stroke=" << primitive_name_.view() << "\n";
    save_primitive();
  } else {
    out << "event error learn " << wiper::to_string(report.status()) << "\n";
  }
  (void)transition(AppState::learn, AppState::idle);
}

void Application::run_planning() {
  use_workspace(WorkspaceUse::planning);
  const Point2<float> start(tool_x_.load(), tool_y_.load());
  const bool rewipe = rewipe_requested_;
  rewipe_requested_ = false;
  table_.rewipe = rewipe ? &wiped_ : nullptr;
  if (!rewipe) {
    wiped_.invalidate();  // a record is of the plan it was wiped by
  }
  // The tick does not read the plan outside EXECUTE: the planner writes it in place (and
  // only on success).
  const Result<TablePlanReport> report =
      workspace_.planner.plan(table_, primitive_, start, *reach_, plan_);
  table_.rewipe = nullptr;
  hal::ConsoleStream out(*reply_port_);
  if (report.ok()) {
    has_plan_ = true;
    plan_changed();
    if (!rewipe && table_.tool_radius_m > 0.0f) {
      (void)wiped_.begin(workspace_.planner.region(), table_.tool_radius_m,
                         TablePlanner::keep_out_band_m(table_.tool_radius_m));
    }
    const PlanMetrics& m = report->metrics;
    out << "event planned copies=" << plan_.copies.size()
        << " coverage=" << hal::Decimal{m.coverage, 5}
        << " required_coverage=" << hal::Decimal{m.required_coverage, 5}
        << " overlap=" << hal::Decimal{m.overlap, 4} << " spill=" << hal::Decimal{m.spill, 4}
        << " path_m=" << hal::Decimal{m.path_length_m, 4} << " via=" << plan_.via.size()
        << " raster=" << report->columns << "x" << report->rows
        << " cell_m=" << hal::Decimal{report->cell_m, 4}
        << " unreachable=" << hal::Decimal{report->unreachable, 4}
        << " iterations=" << static_cast<std::uint32_t>(m.iterations)
        << " search_stopped=" << (m.search_stopped ? 1 : 0)
        << " tool_m=" << hal::Decimal{table_.tool_radius_m, 4};
    // How long the wipe takes from here (`wipe`: docs/commands.md); a plan the estimate
    // refuses (it cannot, once planned) says -1.
    const Result<double> duration_s = plan_duration_s(start);
    out << " duration_s=" << hal::Decimal{duration_s.ok() ? *duration_s : -1.0, 4};
    if (rewipe) {
      out << " rewipe_cells=" << workspace_.planner.rewipe_cells() << "\n";
    } else {
      out << "\n";
      save_plan();  // (a re-wipe's plan is not the table's: the stored plan stays)
    }
  } else if (report.status() == Status::unreachable) {
    // Beyond the arm, or too near a joint limit or a singularity (ReachLimits).
    const Point2<float>& at = workspace_.planner.unreachable_at();
    out << "event error plan unreachable at=" << hal::Decimal{at.x(), 4} << ","
        << hal::Decimal{at.y(), 4} << "\n";
  } else if (report.status() == Status::over_capacity &&
             workspace_.planner.copies_needed() > TablePlanner::kCopyCapacity) {
    // The stroke is too small for the table: say how many copies it would take.
    out << "event error plan over_capacity needs=" << workspace_.planner.copies_needed()
        << " capacity=" << TablePlanner::kCopyCapacity << "\n";
  } else {
    out << "event error " << (rewipe ? "rewipe " : "plan ") << wiper::to_string(report.status())
        << "\n";
  }
  (void)transition(AppState::plan, AppState::idle);
  if (rewipe && report.ok()) {  // and the re-wipe's plan is wiped at once
    const Result<float> period_s = start_wipe();
    if (period_s.ok()) {
      out << "event rewipe copies=" << plan_.copies.size()
          << " period_s=" << hal::Decimal{*period_s, 5} << "\n";
    } else {
      out << "event error rewipe " << wiper::to_string(period_s.status()) << "\n";
    }
  }
}

void Application::save_primitive() {
  // Without storage too: the library is then the one in RAM.
  if (!has_primitive_) {
    return;
  }
  const Status saved = records_.put_stroke(primitive_name_, primitive_);
  if (saved != Status::ok) {
    hal::ConsoleStream(*reply_port_)
        << "event error save-primitive " << wiper::to_string(saved) << "\n";
  }
}

void Application::save_plan() {
  if (!records_.available() || !has_plan_) {
    return;
  }
  const Status saved = records_.save(plan_);
  if (saved != Status::ok) {
    hal::ConsoleStream(*reply_port_) << "event error save-plan " << wiper::to_string(saved) << "\n";
  }
}

bool Application::drop_plan() {
  if (!has_plan_) {
    return false;
  }
  has_plan_ = false;
  plan_.copies.clear();
  plan_.via.clear();
  plan_changed();
  (void)records_.erase_plan();
  return true;
}

}  // namespace wiper::firmware

// The bench's settings (docs/commands.md, "Configuration"): `frame`, `force`, `speed` (and
// `tool`, beside the table commands), each validated with nothing changed on a refusal, saved to
// flash before it takes effect, and loaded at boot.
#include "application.hpp"

namespace wiper::firmware {
namespace {

void print_vector(hal::ConsoleStream& out, const Eigen::Vector3f& v) {
  out << hal::Decimal{v.x(), 5} << "," << hal::Decimal{v.y(), 5} << "," << hal::Decimal{v.z(), 5};
}

// A setting's one numeric argument into `field` of a copy of `settings`, the copy validated:
// malformed_input for none or more, the number's errors, validate()'s.
Status parse_setting(const ConsoleCommand& command, const BoardSettings& settings,
                     float BoardSettings::*field, BoardSettings& next) {
  next = settings;
  float value = 0.0f;
  WIPER_TRY(command.count == 1 ? parse_number(command.arguments[0], value)
                               : Status::malformed_input);
  next.*field = value;
  return next.validate();
}

}  // namespace

void print_settings(hal::ConsoleStream& out, const BoardSettings& settings) {
  out << "frame=";
  print_vector(out, settings.origin);
  out << "/";
  print_vector(out, settings.normal);
  out << "/";
  print_vector(out, settings.x_axis);
  out << " force_n=" << hal::Decimal{settings.force_n, 4}
      << " speed=" << hal::Decimal{settings.speed, 4};
}

bool Application::may_reconfigure(std::string_view verb) {
  const AppState now = state_.load();
  if (now != AppState::idle && now != AppState::done && now != AppState::fault) {
    reply_error(verb, Status::invalid_state) << "from idle, done or fault\n";
    return false;
  }
  if (request_.load() != Request::none) {
    reply_error(verb, Status::invalid_state) << "a request is still pending\n";
    return false;
  }
  return true;
}

Status Application::adopt_settings(std::string_view verb, const BoardSettings& next,
                                   const TablePlanner::Reach& reach) {
  if (records_.available()) {
    if (const Status saved = records_.save(next); saved != Status::ok) {
      reply_error(verb, saved) << "the settings could not be saved; nothing changed\n";
      return saved;
    }
  }
  const bool law_changes = !next.same_frame(settings_) || next.force_n != settings_.force_n;
  settings_ = next;
  reach_.emplace(reach);
  table_.tool_radius_m = next.tool_m;
  if (law_changes) {
    Loop::Reconfiguration change;
    change.origin = next.origin;
    change.normal = next.normal;
    change.x_axis = next.x_axis;
    change.normal_force_n = next.force_n;
    loop_.reconfigure(change);  // the tick takes it at its next cycle
    ++reconfigurations_asked_;
    force_n_.store(next.force_n);
  }
  return Status::ok;
}

void Application::report_reconfiguration() {
  if (reconfigurations_reported_ == reconfigurations_asked_) {
    return;
  }
  const Loop::ReconfigurationOutcome outcome = loop_.reconfiguration();
  if (outcome.taken != reconfigurations_asked_) {
    return;  // the tick has not taken the newest yet
  }
  reconfigurations_reported_ = reconfigurations_asked_;
  if (outcome.status != Status::ok) {
    hal::ConsoleStream(*reply_port_)
        << "event error configure " << wiper::to_string(outcome.status) << "\n";
  }
}

void Application::command_frame(const ConsoleCommand& command) {
  if (!may_reconfigure("frame")) {
    return;
  }
  BoardSettings next = settings_;
  Status parsed = command.count == 3 ? Status::ok : Status::malformed_input;
  for (std::size_t i = 0; parsed == Status::ok && i < 3; ++i) {
    parsed = parse_vector3(command.arguments[i],
                           i == 0 ? next.origin : (i == 1 ? next.normal : next.x_axis));
  }
  const Result<TableFrame<float>> table =
      parsed == Status::ok ? next.table() : Result<TableFrame<float>>(parsed);
  if (!table.ok()) {
    reply_error("frame", table.status())
        << "frame X,Y,Z NX,NY,NZ AX,AY,AZ: the surface's origin, normal and plane x axis in the "
           "arm's base frame (metres; the x axis in the plane within 1 degree)\n";
    return;
  }
  const Result<TablePlanner::Reach> reach = reach_for("frame", *table);
  const bool moved = !next.same_frame(settings_);
  if (!reach.ok() || adopt_settings("frame", next, *reach) != Status::ok) {
    return;
  }
  // A plan is in the old frame's plane and was checked against its reach: it goes.
  const bool dropped = moved && drop_plan();
  if (moved) {
    wiped_.invalidate();
  }
  hal::ConsoleStream out(*reply_port_);
  out << "ok frame ";
  print_settings(out, settings_);
  out << " plan_dropped=" << (dropped ? 1 : 0) << "\n";
}

void Application::command_force(const ConsoleCommand& command) {
  if (!may_reconfigure("force")) {
    return;
  }
  BoardSettings next;
  if (const Status valid = parse_setting(command, settings_, &BoardSettings::force_n, next);
      valid != Status::ok) {
    reply_error("force", valid) << "force N: the normal force set-point, "
                                << hal::Decimal{BoardSettings::kForceMinN, 2} << " to "
                                << hal::Decimal{BoardSettings::kForceMaxN, 2} << " N\n";
    return;
  }
  if (adopt_settings("force", next, *reach_) == Status::ok) {
    hal::ConsoleStream(*reply_port_)
        << "ok force force_n=" << hal::Decimal{next.force_n, 4} << "\n";
  }
}

void Application::command_speed(const ConsoleCommand& command) {
  if (state_.load() == AppState::plan) {
    reply_error("speed", Status::invalid_state) << "not while planning\n";
    return;
  }
  BoardSettings next;
  if (const Status valid = parse_setting(command, settings_, &BoardSettings::speed, next);
      valid != Status::ok) {
    reply_error("speed", valid) << "speed F: the strokes' speed, a fraction "
                                << hal::Decimal{BoardSettings::kSpeedMin, 2} << " to "
                                << hal::Decimal{BoardSettings::kSpeedMax, 2}
                                << " of the set-point speed limit\n";
    return;
  }
  if (adopt_settings("speed", next, *reach_) == Status::ok) {
    hal::ConsoleStream(*reply_port_) << "ok speed speed=" << hal::Decimal{next.speed, 4} << "\n";
  }
}

}  // namespace wiper::firmware

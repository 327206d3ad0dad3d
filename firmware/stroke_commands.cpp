// The strokes' commands (docs/commands.md, "Strokes"): `learn [NAME] [KERNELS]` ends a teach
// and learns into NAME, `use NAME` puts a stored stroke in use (`plan` and `wipe` use it),
// `forget NAME` removes one, `list` shows them. The library is one flash record (records.hpp),
// saved before a change takes effect; a refusal changes nothing.
#include "application.hpp"

namespace wiper::firmware {
namespace {

constexpr const char* kNameRule = "NAME: 1 to 15 of a-z 0-9 _ -, starting with a letter";

}  // namespace

void Application::command_learn(const ConsoleCommand& command) {
  if (state_.load() != AppState::teach) {
    reply_error("learn", Status::invalid_state) << "learn ends a teach\n";
    return;
  }
  // A name starts with a letter, a kernel count with a digit: `learn 25` is as it always was.
  // Without a name the stroke in use is learnt again (the bench scripts' plain `learn`).
  StrokeName name = has_primitive_ ? primitive_name_ : StrokeName::fallback();
  std::size_t next = 0;
  if (command.count > 0 && !(command.arguments[0][0] >= '0' && command.arguments[0][0] <= '9')) {
    const Result<StrokeName> parsed = StrokeName::parse(command.arguments[0]);
    if (!parsed.ok()) {
      reply_error("learn", parsed.status()) << kNameRule << "\n";
      return;
    }
    name = *parsed;
    next = 1;
  }
  std::uint32_t kernels = 25;
  if (command.count > next + 1) {
    reply_error("learn", Status::malformed_input) << "learn [NAME] [KERNELS]\n";
    return;
  }
  if (command.count > next) {
    const Status parsed = parse_unsigned(command.arguments[next], kernels);
    if (parsed != Status::ok || kernels < 1 || kernels > kMaxKernels) {
      reply_error("learn", parsed != Status::ok ? parsed : Status::out_of_range)
          << "kernels must be 1 to " << kMaxKernels << "\n";
      return;
    }
  }
  const StrokeDirectory& strokes = records_.strokes();
  if (!strokes.find(name) && strokes.strokes.full()) {
    reply_error("learn", Status::over_capacity)
        << "the board keeps " << kMaxStrokes << " strokes: forget one first (list)\n";
    return;
  }
  learn_name_ = name;
  kernels_ = kernels;
  request_.store(Request::stop_teaching);
  hal::ConsoleStream(*reply_port_) << "ok learn stroke=" << name.view() << "\n";
}

std::optional<StrokeName> Application::stroke_argument(std::string_view verb,
                                                       const ConsoleCommand& command) {
  if (!may_reconfigure(verb)) {
    return std::nullopt;
  }
  const Result<StrokeName> name = command.count == 1 ? StrokeName::parse(command.arguments[0])
                                                     : Result<StrokeName>(Status::malformed_input);
  if (!name.ok()) {
    reply_error(verb, name.status()) << hal::Escaped{verb} << " NAME; " << kNameRule << "\n";
    return std::nullopt;
  }
  if (!records_.strokes().find(*name)) {
    reply_error(verb, Status::no_record) << "no stroke " << name->view() << " (list)\n";
    return std::nullopt;
  }
  return *name;
}

void Application::command_use(const ConsoleCommand& command) {
  const std::optional<StrokeName> name = stroke_argument("use", command);
  if (!name) {
    return;
  }
  const StrokeSummary* used = records_.strokes().used();
  bool dropped = false;
  if (!(has_primitive_ && primitive_name_ == *name && used != nullptr && used->name == *name)) {
    if (const Status status = records_.use_stroke(*name, primitive_); status != Status::ok) {
      reply_error("use", status) << "the library could not be read or saved; nothing changed\n";
      return;
    }
    has_primitive_ = true;
    primitive_name_ = *name;
    // The plan was laid out with another stroke's footprint and periods.
    dropped = drop_plan();
    wiped_.invalidate();
  }
  hal::ConsoleStream(*reply_port_)
      << "ok use stroke=" << name->view() << " period_s=" << hal::Decimal{primitive_.period_s, 5}
      << " kernels=" << primitive_.models[0].size() << " hull=" << primitive_.hull.size()
      << " plan_dropped=" << (dropped ? 1 : 0) << "\n";
}

void Application::command_forget(const ConsoleCommand& command) {
  const std::optional<StrokeName> name = stroke_argument("forget", command);
  if (!name) {
    return;
  }
  if (const Status status = records_.forget_stroke(*name); status != Status::ok) {
    reply_error("forget", status) << "the library could not be read or saved; nothing changed\n";
    return;
  }
  // The stroke in use may go: then none is, and `plan` asks for one (its plan goes with it).
  bool dropped = false;
  if (has_primitive_ && primitive_name_ == *name) {
    has_primitive_ = false;
    dropped = drop_plan();
    wiped_.invalidate();
  }
  hal::ConsoleStream(*reply_port_)
      << "ok forget forgotten=" << name->view() << " stroke=" << stroke_in_use()
      << " strokes=" << records_.strokes().strokes.size() << " plan_dropped=" << (dropped ? 1 : 0)
      << "\n";
}

void Application::command_list() {
  const StrokeDirectory& strokes = records_.strokes();
  hal::ConsoleStream out(*reply_port_);
  out << "ok list stroke=" << stroke_in_use() << " strokes=" << strokes.strokes.size() << "\n";
  for (std::size_t i = 0; i < strokes.strokes.size(); ++i) {
    const StrokeSummary& s = strokes.strokes[i];
    out << "stroke name=" << s.name.view() << " in_use=" << (i == strokes.in_use ? 1 : 0)
        << " period_s=" << hal::Decimal{s.period_s, 5} << " nrms=" << hal::Decimal{s.nrms, 4}
        << " kernels=" << static_cast<unsigned>(s.kernels) << " hull=" << s.hull << "\n";
  }
}

}  // namespace wiper::firmware

// The board application on the host, against the simulated LWR4 behind the bus: the bench's
// command protocol drives teach → learn → plan → wipe, as the firmware-in-the-loop test does in
// QEMU. Host only (the arm is simulated in double).
#include "application.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "algo/control/lwr4_cell.hpp"
#include "hal/mock/byte_pipe.hpp"
#include "hal/mock/frame_pipe.hpp"
#include "hal/mock/ram_flash.hpp"
#include "hal/mock/simulated_joints.hpp"
#include "sim/bench_loop.hpp"
#include "sim/bench_person.hpp"
#include "sim/guiding_hand.hpp"
#include "sim/lwr4_arm.hpp"
#include "sim/simulated_arm.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using wiper::firmware::AppState;
using Arm = wiper::sim::SimulatedArm;
using V3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.001;

// The firmware's default table (the one cell), in double.
wiper::TableFrame<double> table() {
  return wiper::Lwr4Cell<double>::default_table();
}

// The bench: the arm behind the bus, the person at it, a command line, the board's flash.
struct Bench {
  Bench()
      : arm(wiper::sim::simulated_lwr4(table()).value()),
        joints(frames.second(), arm, wiper::sim::BenchLoop::arm_joints()),
        person(table(), kDt) {}

  Status start() {
    wiper::firmware::Application::Ports ports;
    ports.bus = &frames.first();
    ports.commands = &commands.first();
    ports.storage = &flash;
    ports.retained = retained;
    return app.init(ports);
  }

  // One millisecond: the board's tick and its deferred work, the arm's step under the bench
  // person's hand and `hand`, the board's background.
  void tick(const V3& hand = V3::Zero()) {
    app.control_tick();
    app.deferred();
    arm.set_external_force(person.force(now_s, arm) + hand);
    if (!bus_silent) {
      joints.step();
    }
    now_s += kDt;
    app.background();
    collect();
  }

  void send(const std::string& line) {
    const std::string text = line + "\n";
    CHECK_EQUAL(text.size(), commands.second().write(std::span(
                                 reinterpret_cast<const std::byte*>(text.data()), text.size())));
  }

  void collect() {
    std::array<std::byte, 256> chunk{};
    for (std::size_t n; (n = commands.second().read(chunk)) > 0;) {
      for (std::size_t i = 0; i < n; ++i) {
        const char c = static_cast<char>(chunk[i]);
        if (c == '\n') {
          lines.push_back(partial);
          partial.clear();
        } else {
          partial += c;
        }
      }
    }
  }

  // Ticks until a reply line starting with `prefix` arrives (returned) or `max_ticks` pass ("").
  std::string await(const std::string& prefix, int max_ticks = 1000) {
    for (int k = 0; k <= max_ticks; ++k) {
      for (std::size_t i = seen; i < lines.size(); ++i) {
        if (lines[i].rfind(prefix, 0) == 0) {
          seen = i + 1;
          return lines[i];
        }
      }
      tick();
    }
    return "";
  }

  // Sends `command`; the first line after it that starts with `reply` ("" if none).
  std::string ask(const std::string& command, const std::string& reply) {
    send(command);
    return await(reply);
  }

  // The number after `key=` in a reply line.
  static double field(const std::string& line, const std::string& key) {
    const std::size_t at = line.find(" " + key + "=");
    return at == std::string::npos ? std::nan("") : std::stod(line.substr(at + key.size() + 2));
  }

  wiper::hal::mock::FramePipe<8> frames;
  wiper::hal::mock::BytePipe<4096> commands;
  // The records' layout on 4 KiB sectors: the stroke library's slots two sectors each, the
  // plan's, the progress's and the settings' one.
  wiper::hal::mock::RamFlash<10, 4096> flash;
  std::array<std::byte, 64> retained{};  // the board's RAM kept across a warm reset
  bool bus_silent = false;               // the arm answers nothing (a cable pulled)
  Arm arm;
  wiper::hal::mock::SimulatedJoints joints;
  wiper::sim::BenchPerson person;
  double now_s = 0.0;
  wiper::firmware::Application app;
  std::vector<std::string> lines;
  std::string partial;
  std::size_t seen = 0;
};

// The board restarted on the same flash, with `retained` as the RAM it kept (none: a power
// cut), on pipes of its own; `status` says whether its init succeeded.
struct RestartedBoard {
  RestartedBoard(Bench& bench, std::span<std::byte> retained) {
    wiper::firmware::Application::Ports ports;
    ports.bus = &frames.first();
    ports.commands = &commands.first();
    ports.storage = &bench.flash;
    ports.retained = retained;
    status = app.init(ports);
  }
  // What it wrote to the command port so far.
  std::string said() {
    std::string text;
    std::array<std::byte, 512> chunk{};
    for (std::size_t n; (n = commands.second().read(chunk)) > 0;) {
      text.append(reinterpret_cast<const char*>(chunk.data()), n);
    }
    return text;
  }

  wiper::firmware::Application app;
  wiper::hal::mock::BytePipe<4096> commands;
  wiper::hal::mock::FramePipe<8> frames;
  Status status = Status::ok;
};

// The board restarted on the same flash: its stroke and plan load.
void check_restart_keeps_the_records(Bench& bench) {
  const auto restarted = std::make_unique<RestartedBoard>(bench, std::span<std::byte>{});
  CHECK_EQUAL(Status::ok, restarted->status);
  const wiper::firmware::Primitive* before = bench.app.primitive();
  const wiper::firmware::Primitive* after = restarted->app.primitive();
  const wiper::firmware::Plan* planned = bench.app.plan();
  const wiper::firmware::Plan* loaded = restarted->app.plan();
  if (before == nullptr || after == nullptr || planned == nullptr || loaded == nullptr) {
    FAIL("the stroke and the plan are stored and load after a restart");
    return;
  }
  DOUBLES_EQUAL(before->period_s, after->period_s, 0.0);
  UNSIGNED_LONGS_EQUAL(planned->copies.size(), loaded->copies.size());
}

// The `event ready` line of the board restarted on the same flash, with the RAM it retained
// (a warm reset) or without (a power cut).
std::string restart_ready_line(Bench& bench, bool warm) {
  std::array<std::byte, 64> cold{};  // power-on RAM (QEMU's zeros)
  const auto restarted = std::make_unique<RestartedBoard>(
      bench, warm ? std::span<std::byte>(bench.retained) : std::span<std::byte>(cold));
  CHECK_EQUAL(Status::ok, restarted->status);
  return restarted->said();
}

// The `ok status` line of the board restarted on the same flash ("" if it does not answer).
std::string restart_status_line(Bench& bench) {
  const auto restarted = std::make_unique<RestartedBoard>(bench, std::span<std::byte>{});
  CHECK_EQUAL(Status::ok, restarted->status);
  const std::string ask = "status\n";
  (void)restarted->commands.second().write(
      std::span(reinterpret_cast<const std::byte*>(ask.data()), ask.size()));
  std::string text;
  for (int k = 0; k < 10; ++k) {
    restarted->app.background();
    text += restarted->said();
  }
  const std::size_t at = text.find("ok status");
  return at == std::string::npos ? "" : text.substr(at, text.find('\n', at) - at);
}

// TEACH then LEARN: a hand that anticipates the arm's inertia draws an ellipse 20 × 10 cm at
// 1.5 s a turn (or `period_s`), 2 cm over the table, for 7 s after a second's approach from
// where the tool hovers; `learn` ends it. Returns the `event learned` line ("" if none).
std::string teach_ellipse(Bench& bench, double period_s = 1.5,
                          const std::string& learn = "learn 25") {
  bench.send("teach");
  CHECK(!bench.await("ok teach").empty());
  CHECK(!bench.await("event state teach").empty());
  wiper::sim::GuidingHand hand;
  hand.felt_mass_kg = 4.0;
  const V3 hover = bench.arm.tool_position();
  const wiper::TableFrame<double> frame = table();
  const double w = 2 * kPi / period_s;
  auto on_ellipse = [&](double t) {
    return frame.to_world(0.10 * std::sin(w * t), 0.05 * (1 - std::cos(w * t)), 0.02);
  };
  for (int k = 0; k < 8000; ++k) {
    const double t = 0.001 * k;
    const double blend = std::fmin(1.0, t);
    const V3 target = (1 - blend) * hover + blend * on_ellipse(t);
    const V3 velocity = (((1 - blend) * hover + blend * on_ellipse(t + 0.001)) - target) / 0.001;
    bench.tick(hand.force(target, velocity, bench.arm.tool_position(), bench.arm.tool_velocity()));
  }
  bench.send(learn);
  CHECK(!bench.await("ok learn").empty());
  return bench.await("event learned", 100);
}

// One stroke as the paper teaches it (§II): `teach`, the hand brings the tool to the stroke's
// start and `stop` holds it there; `teach` again, a still moment, one turn of the 20 × 10 cm
// ellipse in 1.5 s, still again, `learn` (or the command given). Returns the `event learned`
// line ("" if none).
std::string teach_one_stroke(Bench& bench, const std::string& learn = "learn 25") {
  wiper::sim::GuidingHand hand;
  hand.felt_mass_kg = 4.0;
  const wiper::TableFrame<double> frame = table();
  const double w = 2 * kPi / 1.5;
  auto on_ellipse = [&](double t) {
    const double turned = std::fmin(std::fmax(t, 0.0), 1.5);
    return frame.to_world(0.10 * std::sin(w * turned), 0.05 * (1 - std::cos(w * turned)), 0.02);
  };
  bench.send("teach");
  CHECK(!bench.await("event state teach").empty());
  const V3 hover = bench.arm.tool_position();
  for (int k = 0; k < 1500; ++k) {  // the approach, then still at the start
    const double blend = std::fmin(1.0, 0.001 * k);
    const V3 target = (1 - blend) * hover + blend * on_ellipse(0.0);
    bench.tick(
        hand.force(target, V3::Zero(), bench.arm.tool_position(), bench.arm.tool_velocity()));
  }
  bench.send("stop");
  CHECK(!bench.await("event state idle").empty());
  bench.send("teach");
  CHECK(!bench.await("event state teach").empty());
  for (int k = 0; k < 2500; ++k) {  // 0.5 s still, the turn, 0.5 s still
    const double t = 0.001 * k - 0.5;
    const V3 velocity = (on_ellipse(t + 0.001) - on_ellipse(t)) / 0.001;
    bench.tick(
        hand.force(on_ellipse(t), velocity, bench.arm.tool_position(), bench.arm.tool_velocity()));
  }
  bench.send(learn);
  CHECK(!bench.await("ok learn").empty());
  return bench.await("event learned", 100);
}

// The bench's own measure of the wiped area, independent of the board's: a disc of `radius`
// about the simulated arm's true tool point wherever the table pushed back with 2 N or more
// (a fifth of the set-point), on 2 mm samples of the w × h table centred on the frame's origin.
struct WipedArea {
  WipedArea(double width_m, double height_m, double radius_m)
      : width(width_m),
        height(height_m),
        radius(radius_m),
        columns(static_cast<int>(width_m / kStep)),
        rows(static_cast<int>(height_m / kStep)),
        wiped(static_cast<std::size_t>(columns * rows), 0) {}

  void add(const Arm& arm) {
    if (arm.contact_normal_force() < 2.0) {
      return;
    }
    const V3 p = table().to_plane(arm.tool_position());
    for (int r = 0; r < rows; ++r) {
      const double y = -0.5 * height + (r + 0.5) * kStep;
      if (std::fabs(y - p.y()) > radius) {
        continue;
      }
      for (int c = 0; c < columns; ++c) {
        const double x = -0.5 * width + (c + 0.5) * kStep;
        if ((x - p.x()) * (x - p.x()) + (y - p.y()) * (y - p.y()) <= radius * radius) {
          wiped[static_cast<std::size_t>(r * columns + c)] = 1;
        }
      }
    }
  }
  double coverage() const {
    double sum = 0.0;
    for (const char w : wiped) {
      sum += w;
    }
    return sum / static_cast<double>(wiped.size());
  }

  static constexpr double kStep = 0.002;
  double width;
  double height;
  double radius;
  int columns;
  int rows;
  std::vector<char> wiped;
};

// Ticks until the board leaves EXECUTE (at most 200 s), measuring what it wipes.
// Executes to the end; the seconds it took from the execute request on.
// `lift` (N, base frame) on the tool from `lift_after_s` into the wipe for `lift_for_s`: a
// person lifting it off the table.
double wipe_to_the_end(Bench& bench, WipedArea& area, const V3& lift = V3::Zero(),
                       double lift_after_s = 0.0, double lift_for_s = 0.0) {
  const double asked_s = bench.now_s;
  CHECK(!bench.await("event state execute").empty());
  const double started_s = bench.now_s;
  for (int k = 0; k < 200000 && bench.app.state() == AppState::execute; ++k) {
    const double into = bench.now_s - started_s;
    const bool lifting = into >= lift_after_s && into < lift_after_s + lift_for_s;
    bench.tick(lifting ? lift : V3::Zero());
    area.add(bench.arm);
  }
  CHECK_TEXT(bench.app.state() == AppState::done, wiper::firmware::to_string(bench.app.state()));
  return bench.now_s - asked_s;
}

}  // namespace

TEST_GROUP(Application){};

TEST(Application, TeachLearnPlanAndWipeOverTheCommandProtocol) {
  // On the heap and freed by the end of the test (CppUTest checks for leaks per test).
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  CHECK(!bench.await("event ready").empty());
  for (int k = 0; k < 800; ++k) {
    bench.tick();  // the link comes up, the brakes open, HOLD settles
  }
  bench.send("status");
  const std::string status = bench.await("ok status");
  CHECK_TEXT(status.find("state=idle link=active") != std::string::npos, status.c_str());

  // Commands out of order are refused with their cause.
  bench.send("wipe");
  CHECK(!bench.await("error wipe no_record").empty());
  bench.send("learn");
  CHECK(!bench.await("error learn invalid_state").empty());
  bench.send("polish");
  CHECK(!bench.await("error polish").empty());
  // Outside text in a reply is quoted escaped: one line of printable characters.
  bench.send("pol\x1bish\tnow");
  CHECK(!bench.await("error pol\\x1bish\\tnow invalid_state unknown command").empty());

  // TEACH: a hand that anticipates the arm's inertia draws an ellipse 20 × 10 cm at 1.5 s a
  // turn, 2 cm over the table, for 7 s after a second's approach from where the tool hovers.
  const std::string learned = teach_ellipse(bench);
  DOUBLES_EQUAL(1.5, Bench::field(learned, "period_s"), 0.03);
  CHECK(Bench::field(learned, "nrms") < 0.05);
  CHECK(!bench.await("event state idle").empty());

  // PLAN: a 0.5 m × 0.3 m table reaches past the LWR4's stretched corners and its elbow limit
  // (ReachLimits): what is beyond reach is left out like a keep-out, and said.
  bench.send("table -0.25,-0.15 0.25,-0.15 0.25,0.15 -0.25,0.15");
  CHECK(!bench.await("ok table vertices=4").empty());
  bench.send("plan 3 100000");
  const std::string partly = bench.await("event planned", 100);
  CHECK_TEXT(!partly.empty(), bench.lines.back().c_str());
  CHECK(Bench::field(partly, "unreachable") > 0.05);  // the far corners and the near edge
  CHECK(Bench::field(partly, "copies") >= 4);
  CHECK(!bench.await("event state idle").empty());
  // A 0.4 m × 0.2 m one is within reach.
  bench.send("table -0.2,-0.1 0.2,-0.1 0.2,0.1 -0.2,0.1");
  CHECK(!bench.await("ok table vertices=4").empty());
  bench.send("plan 3 100000");
  const std::string planned = bench.await("event planned", 100);
  CHECK_TEXT(!planned.empty(), bench.lines[bench.lines.size() - 2].c_str());
  const double copies = Bench::field(planned, "copies");
  CHECK(copies >= 4 && copies <= 48);
  CHECK(Bench::field(planned, "required_coverage") >= 0.99);
  DOUBLES_EQUAL(0.0, Bench::field(planned, "unreachable"), 1e-9);

  // EXECUTE to the end: every copy is one period, the force is held on the table. Five
  // seconds in, a person pushes the tool 5 cm aside for a second: the phase halts (Eq. (4)'s
  // braking) and the stroke resumes when they let go.
  bench.send("wipe");
  CHECK(!bench.await("ok wipe").empty());
  CHECK(!bench.await("event state execute").empty());
  auto progress = [&] {
    return static_cast<double>(bench.app.periods_completed()) +
           static_cast<double>(bench.app.last_tick().phase);
  };
  double force_sum = 0.0;
  int pressed = 0;
  double progress_at_push = 0.0;
  double progress_at_release = 0.0;
  for (int k = 0; k < 200000 && bench.app.state() == AppState::execute; ++k) {
    if (k == 5000) {
      bench.person.push(Eigen::Vector2d(0.05, 0.0), bench.now_s + 1.0, bench.arm.tool_position());
      progress_at_push = progress();
    }
    bench.tick();
    if (k == 5999) {
      progress_at_release = progress();
    }
    const auto& t = bench.app.last_tick();
    if (!bench.person.disturbing() && t.execution == wiper::ExecutionState::stroke &&
        bench.arm.contact_normal_force() > 0.0) {
      force_sum += bench.arm.contact_normal_force();
      ++pressed;
    }
  }
  // Unbraked, a second is 1 / 1.5 s ≈ 0.67 of a period.
  CHECK_TEXT(progress_at_release - progress_at_push < 0.2, "the push halts the phase");
  CHECK_TEXT(bench.app.state() == AppState::done, wiper::firmware::to_string(bench.app.state()));
  const std::string done = bench.await("event state done");
  CHECK(Bench::field(done, "periods") >= copies);
  CHECK(pressed > 1000);
  DOUBLES_EQUAL(10.0, force_sum / pressed, 1.0);
  UNSIGNED_LONGS_EQUAL(0, bench.app.counters().law_errors.load());
  CHECK(bench.app.link().state() == wiper::hal::bus::LinkState::active);
  check_restart_keeps_the_records(bench);
}

TEST(Application, ToolPlansTheSweptFootprintAndRewipeWipesWhatItsRecordShowsMissed) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  // `tool R`: refused with its cause and nothing changed, out of range, not a number, none.
  bench.send("tool 0.02");
  CHECK(!bench.await("ok tool tool_m=0.02").empty());
  for (const auto& [bad, cause] :
       std::vector<std::pair<std::string, std::string>>{{"tool -0.01", "out_of_range"},
                                                        {"tool 0.5", "out_of_range"},
                                                        {"tool nan", "malformed_input"},
                                                        {"tool 1e39", "non_finite_input"},
                                                        {"tool x", "malformed_input"},
                                                        {"tool", "malformed_input"},
                                                        {"tool 0.01 0.02", "malformed_input"}}) {
    bench.send(bad);
    const std::string refused = bench.await("error tool " + cause);
    CHECK_TEXT(!refused.empty(), bad.c_str());
  }
  bench.send("status");
  const std::string status = bench.await("ok status");
  CHECK_TEXT(status.find(" tool_m=0.02 ") != std::string::npos, status.c_str());
  bench.send("rewipe");
  CHECK(!bench.await("error rewipe no_record").empty());

  CHECK(!teach_ellipse(bench).empty());
  CHECK(!bench.await("event state idle").empty());
  bench.send("table -0.2,-0.1 0.2,-0.1 0.2,0.1 -0.2,0.1");
  CHECK(!bench.await("ok table vertices=4").empty());
  bench.send("plan 3");
  const std::string planned = bench.await("event planned", 100);
  std::string said;
  for (const std::string& line : bench.lines) {
    said += line + "\n";
  }
  CHECK_TEXT(!planned.empty(), said.c_str());
  CHECK(!bench.await("event state idle").empty());
  // WIPE, measured by the bench on its own; the board keeps its own record.
  WipedArea area(0.4, 0.2, 0.02);
  bench.send("wipe");
  CHECK(!bench.await("ok wipe").empty());
  // Someone lifts the tool off the table for two seconds in the middle of the wipe (30 N up
  // against its 10 N): pieces of strokes are not wiped, and the board's record must see them as
  // the bench does (the closed loop alone leaves almost nothing, and the copies' overlap
  // closes a shorter lift's gap).
  const double took_s = wipe_to_the_end(bench, area, V3(0.0, 0.0, 30.0), 12.0, 2.0);
  // The plan's duration as the board estimated it, against what the simulated arm took
  // (issue 20: within 5 %).
  DOUBLES_EQUAL(took_s, Bench::field(planned, "duration_s"), 0.05 * took_s);
  const double one_pass = area.coverage();
  std::printf("\n  swept coverage after one pass %.4f in %.3f s (%s)\n", one_pass, took_s,
              planned.c_str());
  // The lift left a gap; the bound for one pass undisturbed (issue 18's 0.99) is wipe sim's
  // (tests/tools/wipe_sim_test.py).
  CHECK_TEXT(one_pass >= 0.9, planned.c_str());  // 0.952 measured
  CHECK_TEXT(one_pass < 0.995, planned.c_str());

  // REWIPE: the board's record agrees with the bench's measure; what it shows missed is planned
  // and wiped at once.
  bench.send("rewipe");
  const std::string rewipe = bench.await("ok rewipe");
  CHECK_TEXT(!rewipe.empty(), bench.lines.back().c_str());
  std::printf("  %s\n", rewipe.c_str());
  DOUBLES_EQUAL(one_pass, Bench::field(rewipe, "swept_coverage"), 0.005);
  const std::string replanned = bench.await("event planned", 100);
  CHECK_TEXT(Bench::field(replanned, "rewipe_cells") >= 1, replanned.c_str());
  const std::string started = bench.await("event rewipe", 100);
  CHECK_TEXT(!started.empty(), bench.lines.back().c_str());
  const double rewipe_s = wipe_to_the_end(bench, area);
  DOUBLES_EQUAL(rewipe_s, Bench::field(replanned, "duration_s"), 0.05 * rewipe_s);
  std::printf("  swept coverage over both passes %.4f, the re-wipe in %.3f s (%s; %s)\n",
              area.coverage(), rewipe_s, started.c_str(), replanned.c_str());
  // Issue 18's bound after one re-wipe. What stays are slivers a few millimetres wide along the
  // far edge, narrower than the record's samples (0.69 cm here).
  CHECK(area.coverage() >= 0.999);
  CHECK(area.coverage() > one_pass);
}

TEST(Application, OneDemonstratedStrokeIsLearntAsItsPeriod) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  const std::string learned = teach_one_stroke(bench);
  CHECK_TEXT(!learned.empty(), bench.lines.back().c_str());
  DOUBLES_EQUAL(1.0, Bench::field(learned, "cycles"), 0.0);
  // The hand's 1.5 s turn as the arm followed it (the rests trimmed, a percent or two).
  DOUBLES_EQUAL(1.5, Bench::field(learned, "period_s"), 0.04);
  CHECK(Bench::field(learned, "nrms") < 0.05);
  CHECK(!bench.await("event state idle").empty());
}

TEST(Application, AWipeHeldLongerThanTheStallLimitHoldsAndSaysWhichCopy) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  // `stall S`: refused with its cause and nothing changed; 1 s taken.
  for (const auto& [bad, cause] :
       std::vector<std::pair<std::string, std::string>>{{"stall 0", "out_of_range"},
                                                        {"stall -1", "out_of_range"},
                                                        {"stall 5000", "out_of_range"},
                                                        {"stall nan", "malformed_input"},
                                                        {"stall", "malformed_input"},
                                                        {"stall 1 2", "malformed_input"}}) {
    bench.send(bad);
    CHECK_TEXT(!bench.await("error stall " + cause).empty(), bad.c_str());
  }
  bench.send("stall 1");
  CHECK(!bench.await("ok stall stall_s=1").empty());

  CHECK(!teach_ellipse(bench).empty());
  CHECK(!bench.await("event state idle").empty());
  bench.send("table -0.2,-0.1 0.2,-0.1 0.2,0.1 -0.2,0.1");
  CHECK(!bench.await("ok table vertices=4").empty());
  bench.send("plan 3 100000");
  CHECK(!bench.await("event planned", 100).empty());
  bench.send("wipe");
  CHECK(!bench.await("event state execute").empty());
  for (int k = 0; k < 3000; ++k) {
    bench.tick();
  }
  // A person holds the tool 5 cm aside for 3 s: the phase brakes at once (Eq. (4)), and once it
  // has stayed braked for the limit the board holds and says which copy it was wiping.
  const double held_at_s = bench.now_s;
  const auto copy = bench.app.last_tick().placement;
  bench.person.push(Eigen::Vector2d(0.05, 0.0), held_at_s + 3.0, bench.arm.tool_position());
  const std::string stalled = bench.await("event error wipe stalled", 3000);
  CHECK_TEXT(!stalled.empty(), bench.lines.back().c_str());
  const double after_s = bench.now_s - held_at_s;
  CHECK_TEXT(after_s > 1.0 && after_s < 1.3, std::to_string(after_s).c_str());
  DOUBLES_EQUAL(copy, Bench::field(stalled, "copy"), 0.0);
  CHECK(!bench.await("event state idle", 10).empty());
  CHECK(bench.app.state() == AppState::idle);
  CHECK(bench.app.link().state() == wiper::hal::bus::LinkState::active);  // HOLD, not a fault
  UNSIGNED_LONGS_EQUAL(0, bench.app.counters().law_errors.load());
  // Under the default limit (10 s), a hold of 3 s only halts the phase: see the test above for
  // a push of 1 s through to the end of the wipe.
}

TEST(Application, ResumeContinuesFromTheFirstCopyNotWipedAfterAStopAFaultAndAReset) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  CHECK(!bench.await("event ready primitive=0 plan=0 next_copy=0 progress=none").empty());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  bench.send("resume");
  CHECK(!bench.await("error resume no_record").empty());
  CHECK(!teach_ellipse(bench).empty());
  CHECK(!bench.await("event state idle").empty());
  bench.send("table -0.2,-0.1 0.2,-0.1 0.2,0.1 -0.2,0.1");
  CHECK(!bench.await("ok table vertices=4").empty());
  bench.send("plan 3 100000");
  const std::string planned = bench.await("event planned", 100);
  const auto copies = static_cast<int>(Bench::field(planned, "copies"));
  CHECK(copies >= 4);
  CHECK(!bench.await("event state idle").empty());

  // The copies each wrap reports, in order, over every start of the plan.
  std::vector<int> wiped;
  auto wipe_until = [&](int wraps_wanted) {
    for (int k = 0; k < 60000 && static_cast<int>(wiped.size()) < wraps_wanted &&
                    bench.app.state() == AppState::execute;
         ++k) {
      bench.tick();
      for (std::string line; !(line = bench.await("event wrap", 0)).empty();) {
        wiped.push_back(static_cast<int>(Bench::field(line, "copy")));
      }
    }
  };
  auto status_field = [&](const std::string& key) {
    bench.send("status");
    return Bench::field(bench.await("ok status"), key);
  };
  bench.send("wipe");
  CHECK(!bench.await("event state execute").empty());
  wipe_until(2);
  // A stop halfway through copy 2's stroke: copies 0 and 1 are done, one progress record saved.
  for (int k = 0; k < 700; ++k) {
    bench.tick();
  }
  bench.send("stop");
  CHECK(!bench.await("event state idle").empty());
  DOUBLES_EQUAL(2, status_field("next_copy"), 0.0);
  DOUBLES_EQUAL(1, status_field("progress_writes"), 0.0);
  CHECK(restart_ready_line(bench, true).find("next_copy=2 progress=ram") != std::string::npos);
  CHECK(restart_ready_line(bench, false).find("next_copy=2 progress=flash") != std::string::npos);

  bench.send("resume");
  const std::string resumed = bench.await("ok resume");
  DOUBLES_EQUAL(2, Bench::field(resumed, "from_copy"), 0.0);
  DOUBLES_EQUAL(copies, Bench::field(resumed, "copies"), 0.0);
  CHECK(!bench.await("event state execute").empty());
  wipe_until(3);
  // The arm stops answering for 40 cycles mid-stroke: HOLD after 3, FAULT after 20 (the bus's
  // rules); the progress is saved once more. Then `reset` and the link comes back.
  for (int k = 0; k < 500; ++k) {
    bench.tick();
  }
  bench.bus_silent = true;
  for (int k = 0; k < 40; ++k) {
    bench.tick();
  }
  bench.bus_silent = false;
  CHECK(!bench.await("event state fault").empty());
  CHECK(bench.app.state() == AppState::fault);
  bench.send("resume");
  CHECK(!bench.await("error resume invalid_state").empty());
  bench.send("reset");
  CHECK(!bench.await("ok reset").empty());
  CHECK(!bench.await("event state idle", 2000).empty());
  for (int k = 0; k < 800; ++k) {
    bench.tick();  // the link back to ACTIVE
  }
  DOUBLES_EQUAL(3, status_field("next_copy"), 0.0);
  DOUBLES_EQUAL(2, status_field("progress_writes"), 0.0);
  // A warm reset now would resume from the retained copy 3.
  CHECK(restart_ready_line(bench, true).find("next_copy=3 progress=ram") != std::string::npos);

  bench.send("resume");
  CHECK(!bench.await("ok resume from_copy=3").empty());
  CHECK(!bench.await("event state execute").empty());
  wipe_until(copies + 1);
  CHECK_TEXT(bench.app.state() == AppState::done, wiper::firmware::to_string(bench.app.state()));
  // Every copy wiped exactly once over the three starts, in the plan's order.
  CHECK_EQUAL(static_cast<std::size_t>(copies), wiped.size());
  for (int i = 0; i < static_cast<int>(wiped.size()); ++i) {
    CHECK_EQUAL(i, wiped[static_cast<std::size_t>(i)]);
  }
  // Done: nothing to resume, and no flash write for a wipe that ended by itself.
  bench.send("resume");
  CHECK(!bench.await("error resume empty_input").empty());
  DOUBLES_EQUAL(copies, status_field("next_copy"), 0.0);
  DOUBLES_EQUAL(2, status_field("progress_writes"), 0.0);
  // `wipe` starts the plan again from copy 0; the flash, still at copy 3, is set back to 0 at
  // once, so that a power cut never resumes past what was wiped.
  bench.send("wipe");
  CHECK(!bench.await("ok wipe").empty());
  DOUBLES_EQUAL(0, status_field("next_copy"), 0.0);
  DOUBLES_EQUAL(3, status_field("progress_writes"), 0.0);
  CHECK(restart_ready_line(bench, false).find("next_copy=0 progress=flash") != std::string::npos);
  UNSIGNED_LONGS_EQUAL(0, bench.app.counters().law_errors.load());
}

namespace {

// The command × state table (docs/commands.md, "Commands"): in each state the board can rest
// in, each command's reply and the state it leaves, and nothing changed by a refusal. LEARN and
// PLAN are not in it: the background runs each to its end in one turn, so a command sent
// meanwhile is read in the state they end in.
struct Expected {
  std::string reply;  // the reply's start
  AppState after;
};

// What `status` shows that a command could change (the counters and the tick's figures move by
// themselves).
std::string settled_fields(const std::string& status) {
  std::string out;
  for (const char* key :
       {"state=", "primitive=", "plan=", "tool_m=", "progress_writes=", "stroke=", "strokes="}) {
    const std::size_t at = status.find(std::string(" ") + key);
    out += at == std::string::npos ? std::string("?")
                                   : status.substr(at, status.find(' ', at + 1) - at);
  }
  return out;
}

}  // namespace

TEST(Application, EveryCommandInEveryStateGivesItsReplyAndStateAndARefusalChangesNothing) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  CHECK(!teach_ellipse(bench).empty());
  CHECK(!bench.await("event state idle").empty());
  const std::string table = "table -0.12,-0.06 0.12,-0.06 0.12,0.06 -0.12,0.06";
  bench.send(table);
  CHECK(!bench.await("ok table").empty());
  bench.send("plan 1 20000");
  CHECK(!bench.await("event planned", 100).empty());
  CHECK(!bench.await("event state idle").empty());

  auto state_now = [&] { return bench.app.state(); };
  auto tick_for = [&](int ticks) {
    for (int k = 0; k < ticks; ++k) {
      bench.tick();
    }
  };
  auto link_active = [&] {
    for (int k = 0; k < 3000 && bench.app.link().state() != wiper::hal::bus::LinkState::active;
         ++k) {
      bench.tick();
    }
    tick_for(200);  // HOLD settles
  };
  // Brings the board to `state` from wherever it is.
  auto enter = [&](AppState state) {
    if (state_now() == AppState::fault) {
      bench.send("reset");
      CHECK(!bench.await("ok reset").empty());
    } else if (state_now() != AppState::idle) {
      bench.send("stop");
      CHECK(!bench.await("ok stop").empty());
    }
    tick_for(5);
    link_active();
    CHECK(state_now() == AppState::idle);
    switch (state) {
      case AppState::teach:
        bench.send("teach");
        break;
      case AppState::execute:
      case AppState::done:
        bench.send("wipe");
        break;
      case AppState::fault:
        bench.bus_silent = true;
        tick_for(40);  // HOLD after 3 missed answers, FAULT after 20
        bench.bus_silent = false;
        break;
      default:
        break;
    }
    for (int k = 0; k < 60000 && state_now() != state; ++k) {
      bench.tick();
    }
    CHECK_TEXT(state_now() == state, wiper::firmware::to_string(state_now()));
    bench.seen = bench.lines.size();
  };
  auto status_now = [&] {
    bench.send("status");
    return bench.await("ok status");
  };
  // The reply to the last command: its first line starting "ok " or "error ".
  auto reply = [&] {
    for (int k = 0; k < 200; ++k) {
      for (std::size_t i = bench.seen; i < bench.lines.size(); ++i) {
        const std::string& line = bench.lines[i];
        if (line.rfind("ok ", 0) == 0 || line.rfind("error ", 0) == 0) {
          bench.seen = i + 1;
          return line;
        }
      }
      bench.tick();
    }
    return std::string("(none)");
  };

  using S = AppState;
  const std::vector<S> states{S::idle, S::teach, S::execute, S::done, S::fault};
  // One row per command: the expected reply and state after, in the order of `states`.
  struct Row {
    std::string command;
    std::array<Expected, 5> in;
  };
  const std::vector<Row> rows{
      {"status",
       {{{"ok status", S::idle},
         {"ok status", S::teach},
         {"ok status", S::execute},
         {"ok status", S::done},
         {"ok status", S::fault}}}},
      {"teach",
       {{{"ok teach", S::teach},
         {"error teach invalid_state", S::teach},
         {"error teach invalid_state", S::execute},
         {"ok teach", S::teach},
         {"error teach invalid_state", S::fault}}}},
      {"learn 9",
       {{{"error learn invalid_state", S::idle},
         {"ok learn", S::idle},  // the recording is too short: `event error learn`, idle
         {"error learn invalid_state", S::execute},
         {"error learn invalid_state", S::done},
         {"error learn invalid_state", S::fault}}}},
      {table,
       {{{"ok table", S::idle},
         {"ok table", S::teach},
         {"ok table", S::execute},
         {"ok table", S::done},
         {"ok table", S::fault}}}},
      {"keepout 0.08,0.02 0.1,0.02 0.1,0.04",
       {{{"ok keepout", S::idle},
         {"ok keepout", S::teach},
         {"ok keepout", S::execute},
         {"ok keepout", S::done},
         {"ok keepout", S::fault}}}},
      {"tool 0",
       {{{"ok tool", S::idle},
         {"ok tool", S::teach},
         {"ok tool", S::execute},
         {"ok tool", S::done},
         {"ok tool", S::fault}}}},
      {"stall 10",
       {{{"ok stall", S::idle},
         {"ok stall", S::teach},
         {"ok stall", S::execute},
         {"ok stall", S::done},
         {"ok stall", S::fault}}}},
      {"force 10",
       {{{"ok force", S::idle},
         {"error force invalid_state", S::teach},
         {"error force invalid_state", S::execute},
         {"ok force", S::done},
         {"ok force", S::fault}}}},
      {"speed 0.8",
       {{{"ok speed", S::idle},
         {"ok speed", S::teach},
         {"ok speed", S::execute},
         {"ok speed", S::done},
         {"ok speed", S::fault}}}},
      {"frame 0.58,0,0.25 0,0,1 0,-1,0",  // the frame it has: the plan stays
       {{{"ok frame", S::idle},
         {"error frame invalid_state", S::teach},
         {"error frame invalid_state", S::execute},
         {"ok frame", S::done},
         {"ok frame", S::fault}}}},
      {"plan 1 20000",
       {{{"ok plan", S::idle},
         {"error plan invalid_state", S::teach},
         {"error plan invalid_state", S::execute},
         {"ok plan", S::idle},
         {"error plan invalid_state", S::fault}}}},
      {"wipe",
       {{{"ok wipe", S::execute},
         {"error wipe invalid_state", S::teach},
         {"error wipe invalid_state", S::execute},
         {"ok wipe", S::execute},
         {"error wipe invalid_state", S::fault}}}},
      {"resume",
       {{{"error resume empty_input", S::idle},  // entered from done: every copy wiped
         {"error resume invalid_state", S::teach},
         {"error resume invalid_state", S::execute},
         {"error resume empty_input", S::done},
         {"error resume invalid_state", S::fault}}}},
      {"rewipe",
       {{{"error rewipe no_record", S::idle},
         {"error rewipe invalid_state", S::teach},
         {"error rewipe invalid_state", S::execute},
         {"error rewipe no_record", S::done},
         {"error rewipe invalid_state", S::fault}}}},
      {"stop",
       {{{"ok stop", S::idle},
         {"ok stop", S::idle},
         {"ok stop", S::idle},
         {"ok stop", S::idle},
         {"ok stop", S::fault}}}},
      {"reset",
       {{{"error reset invalid_state", S::idle},
         {"error reset invalid_state", S::teach},
         {"error reset invalid_state", S::execute},
         {"error reset invalid_state", S::done},
         {"ok reset", S::idle}}}},
      {"list",
       {{{"ok list stroke=stroke strokes=1", S::idle},
         {"ok list stroke=stroke strokes=1", S::teach},
         {"ok list stroke=stroke strokes=1", S::execute},
         {"ok list stroke=stroke strokes=1", S::done},
         {"ok list stroke=stroke strokes=1", S::fault}}}},
      {"use stroke",  // the one in use: the plan stays
       {{{"ok use stroke=stroke", S::idle},
         {"error use invalid_state", S::teach},
         {"error use invalid_state", S::execute},
         {"ok use stroke=stroke", S::done},
         {"ok use stroke=stroke", S::fault}}}},
      {"forget circle",
       {{{"error forget no_record", S::idle},
         {"error forget invalid_state", S::teach},
         {"error forget invalid_state", S::execute},
         {"error forget no_record", S::done},
         {"error forget no_record", S::fault}}}},
      {"save",
       {{{"ok save", S::idle},
         {"ok save", S::teach},
         {"ok save", S::execute},
         {"ok save", S::done},
         {"ok save", S::fault}}}},
      {"erase",
       {{{"ok erase", S::idle},
         {"ok erase", S::teach},
         {"ok erase", S::execute},
         {"ok erase", S::done},
         {"ok erase", S::fault}}}},
      {"pace interrupt",
       {{{"ok pace interrupt", S::idle},
         {"ok pace interrupt", S::teach},
         {"ok pace interrupt", S::execute},
         {"ok pace interrupt", S::done},
         {"ok pace interrupt", S::fault}}}},
      {"polish",
       {{{"error polish invalid_state", S::idle},
         {"error polish invalid_state", S::teach},
         {"error polish invalid_state", S::execute},
         {"error polish invalid_state", S::done},
         {"error polish invalid_state", S::fault}}}},
  };
  // Run the plan to its end once, so that idle is entered with nothing left to resume.
  enter(S::done);
  for (const Row& row : rows) {
    for (std::size_t s = 0; s < states.size(); ++s) {
      enter(states[s]);
      const std::string before = settled_fields(status_now());
      bench.send(row.command);
      const std::string answer = reply();
      const Expected& expected = row.in[s];
      const std::string where =
          row.command + " in " + wiper::firmware::to_string(states[s]) + ": " + answer;
      CHECK_TEXT(answer.rfind(expected.reply, 0) == 0, where.c_str());
      tick_for(100);
      CHECK_TEXT(state_now() == expected.after,
                 (where + " -> " + wiper::firmware::to_string(state_now())).c_str());
      if (answer.rfind("error ", 0) == 0) {
        CHECK_TEXT(settled_fields(status_now()) == before, (where + " changed " + before).c_str());
      }
      // A keep-out is undone and a plan started runs to its end, so that each cell starts
      // from the same board: the same table, nothing left to resume.
      if (row.command.rfind("keepout", 0) == 0) {
        bench.send(table);
        CHECK(!bench.await("ok table").empty());
      }
      if (answer.rfind("ok plan", 0) == 0 || answer.rfind("ok wipe", 0) == 0) {
        enter(S::done);
      }
    }
  }
  UNSIGNED_LONGS_EQUAL(0, bench.app.counters().law_errors.load());
}

TEST(Application, BadArgumentsAreRefusedWithTheirCauseAndChangeNothing) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  CHECK(!teach_ellipse(bench).empty());
  CHECK(!bench.await("event state idle").empty());
  bench.send("keepout 0,0 0.05,0 0.05,0.05");
  CHECK(!bench.await("error keepout empty_input").empty());  // before any table
  bench.send("table -0.2,-0.1 0.2,-0.1 0.2,0.1 -0.2,0.1");
  CHECK(!bench.await("ok table").empty());
  bench.send("keepout 0.15,0.05 0.2,0.05 0.2,0.1 0.15,0.1");
  CHECK(!bench.await("ok keepout count=1").empty());
  bench.send("plan 1 20000");
  const std::string planned = bench.await("event planned", 100);
  CHECK(!planned.empty());
  CHECK(!bench.await("event state idle").empty());
  bench.send("status");
  const std::string before = bench.await("ok status");
  const std::vector<std::pair<std::string, std::string>> refused{
      {"table nan,0 0.2,0 0.2,0.2", "malformed_input"},
      {"table inf,0 0.2,0 0.2,0.2", "malformed_input"},
      {"table 1e39,0 0.2,0 0.2,0.2", "non_finite_input"},
      {"table 0,0 0.2,0.2 0.2,0 0,0.2", "self_intersecting"},  // a bow tie
      {"table 0,0 0.1,0 0.2,0", "zero_area"},
      {"table 0,0 0.2,0", "too_few_vertices"},
      {"table 0,0 0.2,0 x", "malformed_input"},
      {"keepout 1,1 1.1,1 1.1,1.1", "outside_region"},  // off the table
      {"keepout 0,0 0.05,0.05 0.05,0 0,0.05", "self_intersecting"},
      {"keepout 0,0 0.05,0 -1e40,0.05", "non_finite_input"},
      {"tool -0.01", "out_of_range"},
      {"tool 0.5", "out_of_range"},
      {"tool 1e39", "non_finite_input"},
      {"tool nan", "malformed_input"},
      {"stall -1", "out_of_range"},
      {"stall inf", "malformed_input"},
      {"plan -1", "malformed_input"},
      {"plan 1 0", "malformed_input"},
      {"plan 99999999999", "malformed_input"},
      {"learn 5", "invalid_state"},  // (learn ends a teach)
      {"use", "malformed_input"},
      {"use Stroke", "malformed_input"},
      {"use 2nd", "malformed_input"},
      {"use circle", "no_record"},
      {"forget", "malformed_input"},
      {"forget stroke circle", "malformed_input"},
      {"forget circle", "no_record"},
  };
  for (const auto& [command, cause] : refused) {
    bench.send(command);
    const std::string verb = command.substr(0, command.find(' '));
    const std::string answer = bench.await("error " + verb + " ", 20);
    CHECK_TEXT(answer.rfind("error " + verb + " " + cause + " ", 0) == 0,
               (command + ": " + answer).c_str());
    CHECK_TEXT(answer.find('\n') == std::string::npos, answer.c_str());
  }
  bench.send("status");
  const std::string after = bench.await("ok status");
  CHECK_EQUAL(settled_fields(before), settled_fields(after));
  // The table and its keep-out are as they were: the same seed plans the same layout (the path,
  // from where the tool rests now, may differ by its drift in HOLD).
  bench.send("plan 1 20000");
  const std::string again = bench.await("event planned", 100);
  CHECK_EQUAL(planned.substr(0, planned.find(" path_m=")), again.substr(0, again.find(" path_m=")));
}

TEST(Application, TheSettingsAreValidatedStoredLoadedAtBootAndShapeThePlanAndTheWipe) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  const std::string defaults = "frame=0.58,0,0.25/0,0,1/0,-1,0 force_n=10 speed=0.8";
  const std::string before = bench.ask("status", "ok status");
  CHECK_TEXT(before.find(defaults) != std::string::npos, before.c_str());
  // Refused with their cause, and nothing changes.
  for (const auto& [bad, cause] : std::vector<std::pair<std::string, std::string>>{
           {"force 1.9", "out_of_range"},
           {"force 30.5", "out_of_range"},
           {"force nan", "malformed_input"},
           {"force", "malformed_input"},
           {"force 10 12", "malformed_input"},
           {"speed 0.05", "out_of_range"},
           {"speed 1.01", "out_of_range"},
           {"speed 1e39", "non_finite_input"},
           {"frame 0.58,0 0,0,1 0,-1,0", "malformed_input"},
           {"frame 0.58,0,0.25 0,0,1", "malformed_input"},
           {"frame 0.58,0,0.25 0,0,0 0,-1,0", "degenerate_input"},     // no normal
           {"frame 0.58,0,0.25 0,0,1 0,0,2", "degenerate_input"},      // the x axis along it
           {"frame 0.58,0,0.25 0,0,1 0,-1,0.05", "degenerate_input"},  // 2.9° out of the plane
           {"frame 2,0,0.25 0,0,1 0,-1,0", "unreachable"},             // beyond the arm
       }) {
    bench.send(bad);
    const std::string verb = bad.substr(0, bad.find(' '));
    const std::string refused = bench.await("error " + verb + " " + cause);
    CHECK_TEXT(!refused.empty(), (bad + " -> " + bench.lines.back()).c_str());
  }
  const std::string unchanged = bench.ask("status", "ok status");
  CHECK_TEXT(unchanged.find(defaults) != std::string::npos, unchanged.c_str());

  // The same table surface, its origin 5 cm further along the base's x (the plane's y): the law
  // takes the frame at the next tick and holds the arm where it is, which the board now sees
  // 5 cm lower in plane y.
  const std::string framed = bench.ask("frame 0.63,0,0.25 0,0,1 0,-1,0", "ok frame");
  CHECK_TEXT(framed.find("frame=0.63,0,0.25/0,0,1/0,-1,0") != std::string::npos, framed.c_str());
  for (int k = 0; k < 50; ++k) {
    bench.tick();
  }
  const std::string moved = bench.ask("status", "ok status");
  const auto tool_y = [](const std::string& line) {
    const std::size_t at = line.find(" tool=");
    return std::stod(line.substr(line.find(',', at) + 1));
  };
  DOUBLES_EQUAL(tool_y(before) - 0.05, tool_y(moved), 0.002);
  CHECK_TEXT(moved.find("state=idle link=active") != std::string::npos, moved.c_str());
  CHECK(!bench.ask("force 15", "ok force force_n=15").empty());
  CHECK(!bench.ask("speed 0.2", "ok speed speed=0.2").empty());
  CHECK(!bench.ask("tool 0.01", "ok tool tool_m=0.01").empty());
  const std::string stored = "frame=0.63,0,0.25/0,0,1/0,-1,0 force_n=15 speed=0.2";
  const std::string restarted = restart_status_line(bench);
  CHECK_TEXT(restarted.find(stored) != std::string::npos, restarted.c_str());
  CHECK_TEXT(restarted.find(" tool_m=0.01 ") != std::string::npos, restarted.c_str());

  // They shape the plan and the wipe: the table in the new frame's plane (its origin 5 cm on),
  // the strokes at the speed (a tenth of the filter's limit takes twice a fifth's period: the
  // speed limit binds), the force held.
  CHECK(!teach_ellipse(bench).empty());
  CHECK(!bench.await("event state idle").empty());
  CHECK(!bench.ask("table -0.2,-0.15 0.2,-0.15 0.2,0.05 -0.2,0.05", "ok table vertices=4").empty());
  bench.send("plan 3");
  const std::string planned = bench.await("event planned", 100);
  CHECK_TEXT(!planned.empty(), bench.lines.back().c_str());
  DOUBLES_EQUAL(0.0, Bench::field(planned, "unreachable"), 1e-9);
  CHECK(!bench.await("event state idle").empty());
  const std::string fifth = bench.ask("wipe", "ok wipe");
  CHECK(!bench.await("event state execute").empty());
  double force_sum = 0.0;
  int pressed = 0;
  for (int k = 0; k < 6000 && bench.app.state() == AppState::execute; ++k) {
    bench.tick();
    const auto& t = bench.app.last_tick();
    if (k > 2000 && t.execution == wiper::ExecutionState::stroke &&
        bench.arm.contact_normal_force() > 0.0) {
      force_sum += bench.arm.contact_normal_force();
      ++pressed;
    }
  }
  CHECK(pressed > 1000);
  DOUBLES_EQUAL(15.0, force_sum / pressed, 1.0);
  CHECK(!bench.ask("stop", "event state idle").empty());
  CHECK(!bench.ask("speed 0.1", "ok speed").empty());
  const std::string tenth = bench.ask("wipe", "ok wipe");
  std::printf("\n  force %.3f N pressed; period %.4f s at speed 0.2, %.4f s at 0.1 (%s)\n",
              force_sum / pressed, Bench::field(fifth, "period_s"), Bench::field(tenth, "period_s"),
              planned.c_str());
  DOUBLES_EQUAL(2.0 * Bench::field(fifth, "period_s"), Bench::field(tenth, "period_s"),
                1e-3 * Bench::field(tenth, "period_s"));
  CHECK(!bench.ask("stop", "event state idle").empty());
  // A new frame drops the plan (it was made in the old one's plane, checked against its reach).
  const std::string back = bench.ask("frame 0.58,0,0.25 0,0,1 0,-1,0", "ok frame");
  CHECK_TEXT(back.find("plan_dropped=1") != std::string::npos, back.c_str());
  CHECK(!bench.ask("wipe", "error wipe no_record").empty());
}

TEST(Application, NamedStrokesAreLearntListedUsedAndForgottenAndSurviveARestart) {
  const auto owned = std::make_unique<Bench>();
  Bench& bench = *owned;
  CHECK_EQUAL(Status::ok, bench.start());
  CHECK(!bench.await("event ready primitive=0 plan=0 next_copy=0 progress=none stroke=- strokes=0")
             .empty());
  for (int k = 0; k < 800; ++k) {
    bench.tick();
  }
  // Two strokes by name: the ellipse at 1.5 s a turn and at 2.2 s.
  const std::string wide = teach_ellipse(bench, 1.5, "learn wide 25");
  CHECK_TEXT(wide.find(" stroke=wide") != std::string::npos, wide.c_str());
  CHECK(!bench.await("event state idle").empty());
  const std::string slow = teach_ellipse(bench, 2.2, "learn slow");
  CHECK_TEXT(slow.find(" stroke=slow") != std::string::npos, slow.c_str());
  DOUBLES_EQUAL(2.2, Bench::field(slow, "period_s"), 0.05);
  CHECK(!bench.await("event state idle").empty());
  // `list`: its reply, then one line per stroke in the order learnt, the last one learnt in use.
  CHECK(!bench.ask("list", "ok list stroke=slow strokes=2").empty());
  const std::string first = bench.await("stroke name=");
  const std::string second = bench.await("stroke name=");
  CHECK_TEXT(first.rfind("stroke name=wide in_use=0 period_s=", 0) == 0, first.c_str());
  CHECK_TEXT(second.rfind("stroke name=slow in_use=1 period_s=", 0) == 0, second.c_str());
  DOUBLES_EQUAL(Bench::field(wide, "period_s"), Bench::field(first, "period_s"), 1e-4);
  DOUBLES_EQUAL(Bench::field(slow, "period_s"), Bench::field(second, "period_s"), 1e-4);
  DOUBLES_EQUAL(25.0, Bench::field(second, "kernels"), 0.0);
  DOUBLES_EQUAL(Bench::field(slow, "hull"), Bench::field(second, "hull"), 0.0);

  // `plan` uses the stroke in use; `use` puts the other in use and drops the plan made with it.
  CHECK(!bench.ask("table -0.2,-0.1 0.2,-0.1 0.2,0.1 -0.2,0.1", "ok table").empty());
  CHECK(!bench.ask("plan 1 20000", "event planned").empty());
  CHECK(!bench.await("event state idle").empty());
  const std::string used = bench.ask("use wide", "ok use");
  CHECK_TEXT(used.rfind("ok use stroke=wide period_s=", 0) == 0, used.c_str());
  CHECK_TEXT(used.find(" kernels=25 ") != std::string::npos, used.c_str());
  CHECK_TEXT(used.find(" plan_dropped=1") != std::string::npos, used.c_str());
  DOUBLES_EQUAL(Bench::field(wide, "period_s"), Bench::field(used, "period_s"), 1e-4);
  DOUBLES_EQUAL(Bench::field(wide, "period_s"), bench.app.primitive()->period_s, 1e-4);
  const std::string status = bench.ask("status", "ok status");
  CHECK_TEXT(status.find(" plan=0 ") != std::string::npos, status.c_str());
  CHECK_TEXT(status.find(" stroke=wide strokes=2") != std::string::npos, status.c_str());
  CHECK(!bench.ask("wipe", "error wipe no_record").empty());
  const std::string planned = bench.ask("plan 1 20000", "event planned");
  CHECK(!planned.empty());
  CHECK(!bench.await("event state idle").empty());
  const std::string again = bench.ask("use wide", "ok use");  // in use already: the plan stays
  CHECK_TEXT(again.find(" plan_dropped=0") != std::string::npos, again.c_str());
  std::printf("\n  %s\n  %s\n  %s\n", first.c_str(), second.c_str(), used.c_str());

  // The board restarted on its flash has both strokes, the one in use and its plan.
  {
    const auto restarted = std::make_unique<RestartedBoard>(bench, std::span<std::byte>{});
    CHECK_EQUAL(Status::ok, restarted->status);
    const std::string ready = restarted->said();
    const std::string expected =
        "primitive=1 plan=" + std::to_string(static_cast<int>(Bench::field(planned, "copies"))) +
        " next_copy=0 progress=none stroke=wide strokes=2";
    CHECK_TEXT(ready.find(expected) != std::string::npos, ready.c_str());
    const wiper::firmware::StrokeDirectory& strokes = restarted->app.strokes();
    UNSIGNED_LONGS_EQUAL(2, strokes.strokes.size());
    CHECK(strokes.strokes[0].name.view() == "wide" && strokes.strokes[1].name.view() == "slow");
    const auto* before = bench.app.primitive();
    const auto* after = restarted->app.primitive();
    CHECK(before != nullptr && after != nullptr);
    if (before != nullptr && after != nullptr) {
      DOUBLES_EQUAL(before->period_s, after->period_s, 0.0);
    }
    CHECK(restarted->app.plan() != nullptr);
  }

  // `forget`: another stroke goes alone; the one in use takes its plan with it, and then
  // nothing is in use: `plan` asks for a stroke.
  const std::string forgot = bench.ask("forget slow", "ok forget");
  STRCMP_EQUAL("ok forget forgotten=slow stroke=wide strokes=1 plan_dropped=0", forgot.c_str());
  const std::string last = bench.ask("forget wide", "ok forget");
  STRCMP_EQUAL("ok forget forgotten=wide stroke=- strokes=0 plan_dropped=1", last.c_str());
  CHECK(!bench.ask("plan 1 20000", "error plan no_record").empty());
  CHECK(!bench.ask("use wide", "error use no_record").empty());
  CHECK(!bench.ask("list", "ok list stroke=- strokes=0").empty());
  CHECK(restart_ready_line(bench, false).find("primitive=0 plan=0") != std::string::npos);

  // Plain `learn` with nothing in use learns "stroke" (the bench scripts' learn); three more
  // fill the library, a fifth name is refused while the teach goes on, and a name it holds is
  // learnt again in its place.
  const std::string plain = teach_one_stroke(bench, "learn");
  CHECK_TEXT(plain.find(" stroke=stroke") != std::string::npos, plain.c_str());
  CHECK(!bench.await("event state idle").empty());
  for (const char* name : {"b", "c", "d"}) {
    CHECK(!teach_one_stroke(bench, std::string("learn ") + name).empty());
    CHECK(!bench.await("event state idle").empty());
  }
  CHECK(!bench.ask("teach", "event state teach").empty());
  CHECK(!bench.ask("learn e", "error learn over_capacity").empty());
  CHECK(!bench.ask("learn Wide", "error learn malformed_input").empty());
  CHECK(!bench.ask("learn d 25 9", "error learn malformed_input").empty());
  CHECK(bench.app.state() == AppState::teach);
  CHECK(!bench.ask("stop", "event state idle").empty());
  const std::string replaced = teach_one_stroke(bench, "learn b");
  CHECK_TEXT(replaced.find(" stroke=b") != std::string::npos, replaced.c_str());
  CHECK(!bench.await("event state idle").empty());
  CHECK(!bench.ask("list", "ok list stroke=b strokes=4").empty());
  for (const char* name : {"stroke", "b", "c", "d"}) {
    const std::string line = bench.await("stroke name=");
    CHECK_TEXT(line.rfind(std::string("stroke name=") + name + " ", 0) == 0, line.c_str());
  }
  CHECK(restart_status_line(bench).find(" stroke=b strokes=4") != std::string::npos);
}

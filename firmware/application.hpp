#pragma once

#include <atomic>
#include <cstdint>

#include "algo/control/control_loop.hpp"
#include "capacities.hpp"
#include "console_command.hpp"
#include "hal/bus/board_link.hpp"
#include "hal/bus/link_state_machine.hpp"
#include "hal/console_stream.hpp"
#include "hal/flash_storage.hpp"
#include "records.hpp"
#include "stored_data.hpp"
#include "stroke_learner.hpp"
#include "stroke_recorder.hpp"
#include "table_planner.hpp"
#include "wipe_progress.hpp"
#include "wiped_record.hpp"

namespace wiper::firmware {

/// `frame=OX,OY,OZ/NX,NY,NZ/AX,AY,AZ force_n= speed=` (status, ok frame).
void print_settings(hal::ConsoleStream& out, const BoardSettings& settings);

/// The application's states (docs/commands.md, "States").
enum class AppState : std::uint8_t {
  idle,     ///< HOLD at the measured pose; waiting for a command
  teach,    ///< gravity-compensated, recording the hand's stroke at 1 kHz
  learn,    ///< HOLD; the background fits the primitive
  plan,     ///< HOLD; the background plans the table
  execute,  ///< wiping the plan copy by copy
  done,     ///< HOLD where the last stroke ended
  fault,    ///< torque off or joint-local HOLD per the bus rules until `reset`
};

const char* to_string(AppState state);

/// The board application: a 1 ms control tick — the control loop (algo/control/
/// control_loop.hpp: bus receive → link → kinematics → generator → impedance → bus send) and
/// the application's states around it (control_tick.cpp) — and a background that serves the
/// bench's commands (command_interpreter.cpp), learns, plans and keeps the records
/// (records.hpp). The tick runs
/// in the tick interrupt, the background in the main loop; they share only the atomics below
/// and hand work over by request (docs/firmware.md). Allocation-free; make it static (it is
/// large).
class Application {
 public:
  using Loop = ControlLoop<float, kMaxKernels, kMaxCopies, kMaxVia>;
  using Controller = Loop::Controller;
  /// The newest kRecorderSeconds of the hand's stroke, kRecorderRateHz averaged from 1 kHz.
  using Recorder = StrokeRecorder<kRecorderSeconds * kRecorderRateHz, 1000 / kRecorderRateHz>;

  struct Ports {
    hal::bus::FrameTransport* bus = nullptr;  ///< to the arm's joints
    hal::ByteTransport* commands = nullptr;   ///< the bench
    hal::FlashStorage* storage = nullptr;     ///< the records (optional)
    /// The board's clock (board::now_ns), to time the tick's parts for `status` (optional).
    std::uint64_t (*clock_ns)() = nullptr;
    /// RAM that keeps its contents across a warm reset (board::retained_memory()), for the
    /// wipe's progress (optional: without it a reset resumes from the last stop or fault).
    std::span<std::byte> retained{};
    /// The joint bus's session this boot opens (boot_count.hpp; 1 by default).
    std::uint32_t bus_session = 1;
    /// The main loop's sign of life from inside a long job (a plan's search; optional):
    /// main.cpp's MainLoopWatch.
    void (*alive)() = nullptr;
  };

  /// Counters for the console (written by the tick, read anywhere).
  struct Counters {
    std::atomic<std::uint32_t> ticks{0};
    std::atomic<std::uint32_t> overruns{0};
    std::atomic<std::uint32_t> bus_missed{0};
    std::atomic<std::uint32_t> law_errors{0};
    /// The longest control tick (board::now_ns; under QEMU -icount shift=0, instructions), in
    /// any state and in EXECUTE.
    std::atomic<std::uint32_t> tick_max_ns{0};
    std::atomic<std::uint32_t> tick_max_execute_ns{0};
    /// When the longest tick ran (the bus clock, µs), to find what it did in a trace.
    std::atomic<std::uint32_t> tick_max_at_us{0};
    /// The longest tick in the core's cycles (the stm32h743's DWT CYCCNT; host I/O included on
    /// the emulator's simulation bus, where tick_max_ns leaves it out).
    std::atomic<std::uint32_t> tick_max_cycles{0};
  };

  /// What one control_tick took, as the caller (the tick interrupt or the lock-step loop)
  /// timed it, in ns and in the core's cycles (board::cycle_count; 0 without a counter): kept
  /// as the maxima in counters().
  void note_tick_duration(std::uint64_t ns, std::uint32_t cycles = 0);

  /// Repeated overruns after which the tick asks for HOLD.
  static constexpr std::uint32_t kOverrunsToHold = 3;
  /// The stall watchdog: in EXECUTE, the phase braked to under this fraction of its speed
  /// (Eq. (4)'s factor: someone holds the tool, or it is stuck) for `stall S` seconds (default
  /// kDefaultStallS) → HOLD, with `event error wipe stalled copy=K`.
  static constexpr float kStalledBraking = 0.1f;
  static constexpr float kDefaultStallS = 10.0f;
  static constexpr float kMaxStallS = 3600.0f;

  /// Sets up the arm model (KUKA LWR4), the default table frame and the bus; loads the stored
  /// strokes, the one in use and its plan if there are valid ones. invalid_state without a bus
  /// or command port.
  Status init(const Ports& ports);

  /// One 1 ms control tick. `previous_overran`: the caller saw the last tick miss its deadline.
  /// Bounded time, never waits.
  void control_tick(bool previous_overran = false);

  /// The background: one command, or one long job (LEARN, PLAN) to its end. Call in a loop.
  void background();

  /// The tick's deferred work (the control loop's background: the damping design it asked
  /// for), due after a tick. Run it where the tick preempts it and it preempts background()'s
  /// long jobs: the board's deferred interrupt (PendSV), or right after the tick without one.
  /// It also marks the tool's pressing points on the record of what was wiped (WipedRecord).
  void deferred();
  bool deferred_due() const {
    return loop_.background_due() || pressed_sequence_.load() != marked_sequence_.load();
  }

  AppState state() const { return state_.load(); }
  const Counters& counters() const { return counters_; }
  const hal::bus::LinkStateMachine& link() const { return link_->machine(); }
  const Controller& controller() const { return loop_.controller(); }
  /// The worst cost of each part of the tick so far (Ports::clock_ns's nanoseconds).
  const LoopProfile& tick_profile() const { return loop_.profile(); }
  const Primitive* primitive() const { return has_primitive_ ? &primitive_ : nullptr; }
  /// The strokes the board keeps (`list`) and the name of the one in use ("-" for none).
  const StrokeDirectory& strokes() const { return records_.strokes(); }
  std::string_view stroke_in_use() const { return has_primitive_ ? primitive_name_.view() : "-"; }
  const Plan* plan() const { return has_plan_ ? &plan_ : nullptr; }
  /// The last tick's result (EXECUTE's set-point, phase, braking; the measured tool point).
  const Controller::Tick& last_tick() const { return last_tick_; }
  std::uint32_t periods_completed() const { return periods_.load(); }
  /// The first copy of the plan not yet wiped (`resume` starts there), and where the progress
  /// came from at init: "ram" (retained across a warm reset), "flash" (the last stop or fault),
  /// "none".
  std::uint16_t next_copy() const { return next_copy_.load(); }
  const char* progress_source() const { return progress_source_; }
  /// Progress records written to flash since init (docs/reliability.md, "Resume").
  std::uint32_t progress_writes() const { return progress_writes_; }
  /// Lock-step pacing (`pace lockstep`, for a simulated arm, docs/firmware.md): the main loop
  /// runs a tick when the arm's answer to the last command has arrived, instead of the tick
  /// interrupt. poll_answer() receives it (true once it is in; the next tick uses it).
  bool lockstep() const { return lockstep_.load(); }
  void use_lockstep() { lockstep_.store(true); }
  /// Whether background() has work now (a long job, or command bytes waiting).
  bool background_pending();
  bool poll_answer();

  /// The bench sent `exit`: the main loop stops the tick and ends (QEMU exits; a real board
  /// resets). The arm, no longer commanded, brakes by the bus's timeout rule.
  bool exit_requested() const { return exit_requested_; }

 private:
  enum class Request : std::uint8_t { none, teach, stop_teaching, hold, execute, fault_reset };
  union Workspace {
    Workspace() {}
    ~Workspace() {}
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;
    struct Teaching {
      Recorder recorder;
      StrokeLearner learner;
    } teaching;
    TablePlanner planner;
  };
  enum class WorkspaceUse : std::uint8_t { none, teaching, planning };

  void handle(const ConsoleCommand& command);
  /// Starts the line `error VERB CAUSE `; the caller adds why and the newline.
  hal::ConsoleStream reply_error(std::string_view verb, Status status);
  void command_status();
  void command_teach();
  void command_learn(const ConsoleCommand& command);
  void command_use(const ConsoleCommand& command);
  void command_forget(const ConsoleCommand& command);
  void command_list();
  /// `use NAME`'s and `forget NAME`'s name of a stored stroke, when `verb` may change the stroke
  /// (may_reconfigure), or none with the error replied.
  std::optional<StrokeName> stroke_argument(std::string_view verb, const ConsoleCommand& command);
  void command_table(const ConsoleCommand& command);
  void command_keep_out(const ConsoleCommand& command);
  void command_tool(const ConsoleCommand& command);
  void command_stall(const ConsoleCommand& command);
  void command_frame(const ConsoleCommand& command);
  void command_force(const ConsoleCommand& command);
  void command_speed(const ConsoleCommand& command);
  /// Whether `verb` may change what the law runs with now (idle, done or fault, no request
  /// pending; the error is replied otherwise).
  bool may_reconfigure(std::string_view verb);
  /// Saves `next` and makes it the board's: the law's frame and force (handed to the tick), the
  /// reach a plan keeps within. The store's error is replied and nothing changes on one.
  Status adopt_settings(std::string_view verb, const BoardSettings& next,
                        const TablePlanner::Reach& reach);
  /// The reach check for `table` (the cell's arm), or the error replied for `verb`.
  Result<TablePlanner::Reach> reach_for(std::string_view verb, const TableFrame<float>& table);
  /// The cell's reach check on `table` (Lwr4Cell::reach_check: its seed's inverse kinematics),
  /// in a frame of its own, not inlined into init()'s.
  [[gnu::noinline]] static Result<TablePlanner::Reach> cell_reach(const TableFrame<float>& table);
  /// The plan goes (made in another frame or with another stroke), its record erased: whether
  /// there was one.
  bool drop_plan();
  /// A reconfiguration the tick refused: `event error configure CAUSE`.
  void report_reconfiguration();
  void command_plan(const ConsoleCommand& command);
  void command_rewipe();
  void command_wipe(const ConsoleCommand& command);
  void command_resume();
  /// Whether `verb` may start a wipe now: the state, the link, the records, no request pending
  /// (the error is replied otherwise).
  bool may_start_wipe(std::string_view verb);
  void command_stop();
  void command_reset();
  void command_save();
  void command_erase();
  void run_learning();
  void run_planning();
  /// Prepares the plan's execution and asks the tick to start it from `first_copy`; the period
  /// it runs at.
  Result<float> start_wipe(std::uint16_t first_copy = 0);
  /// The period the plan's strokes run at: the taught one or longer, within the speed limit.
  float running_period_s() const;
  /// How long the plan takes from the tool at `from` (PlanDurationEstimator), in seconds.
  Result<double> plan_duration_s(const Point2<float>& from) const;
  /// The plan changed (planned, learnt, loaded): its fingerprint, and nothing of it wiped yet.
  void plan_changed();
  WipeProgress progress() const;
  /// At init: the progress retained in RAM if it is of the loaded plan, else the flash's.
  void restore_progress();
  /// In the background: the retained copy follows every copy completed; a wipe that stopped or
  /// faulted saves its progress to flash once.
  void keep_progress(AppState was, AppState now);
  void save_progress();
  void mark_pressed();
  void use_workspace(WorkspaceUse use);
  /// The primitive in use into the library under its name, the plan: `event error save-… CAUSE`
  /// if the flash refuses.
  void save_primitive();
  void save_plan();
  bool transition(AppState from, AppState to) { return state_.compare_exchange_strong(from, to); }
  static LoopRequest to_loop(Request request);
  void watch_for_a_stall();
  void follow_loop(Request request, const Loop::Tick& tick);
  void report_changes();
  Recorder& recorder() { return workspace_.teaching.recorder; }

  std::optional<hal::bus::BoardLink> link_;
  Loop loop_;
  Loop::Plan execution_plan_;                 // what an execute request starts (prepared before it)
  std::uint16_t execution_first_copy_ = 0;    // … and from which copy
  std::optional<TablePlanner::Reach> reach_;  // what a plan must keep within (set by init)
  Controller::Tick last_tick_{};
  Counters counters_;
  std::atomic<AppState> state_{AppState::idle};
  std::atomic<Request> request_{Request::none};
  std::atomic<std::uint32_t> periods_{0};
  // The last phase wrap in EXECUTE, for `event wrap` (the bench cuts the measured motion into
  // strokes by it): the tick's bus time, when that period of the stroke began, and the copy
  // that ended. The begin lets the bench leave out the transits between copies.
  std::atomic<std::uint32_t> wrap_time_us_{0};
  std::atomic<std::uint32_t> wrap_begin_us_{0};
  std::uint32_t stroke_begin_us_ = 0;  // the tick's own: when the running period began
  bool in_stroke_ = false;
  std::atomic<std::uint16_t> wrap_copy_{0};
  std::uint32_t reported_periods_ = 0;
  std::atomic<bool> controller_started_{false};  // the loop's law runs (the link is ACTIVE)
  std::atomic<hal::bus::LinkState> link_state_{hal::bus::LinkState::init};
  std::atomic<Status> request_error_{Status::ok};
  std::atomic<float> tool_x_{0.0f};
  std::atomic<float> tool_y_{0.0f};
  std::atomic<float> phase_{0.0f};
  AppState reported_state_ = AppState::idle;
  std::uint32_t consecutive_overruns_ = 0;
  std::atomic<std::uint32_t> time_us_{0};  ///< the bus clock after the last tick: 1000 per tick
  bool hold_requested_ = false;
  bool exit_requested_ = false;
  // The stall watchdog: its limit in ticks (set by the background's `stall S`), the tick's count
  // of braked ticks, a HOLD it asks of the next tick, and the copy that stalled for the event.
  std::atomic<std::uint32_t> stall_limit_ticks_{static_cast<std::uint32_t>(kDefaultStallS * 1000)};
  std::uint32_t braked_ticks_ = 0;
  bool stall_hold_pending_ = false;
  std::atomic<bool> stalled_{false};
  std::atomic<std::uint16_t> stalled_copy_{0};
  std::atomic<bool> lockstep_{false};

  Workspace workspace_;
  WorkspaceUse workspace_use_ = WorkspaceUse::none;
  std::size_t kernels_ = 25;
  StrokeName learn_name_ = StrokeName::fallback();  // what the LEARN in progress is stored as
  Primitive primitive_;                             // the stroke in use
  bool has_primitive_ = false;
  StrokeName primitive_name_ = StrokeName::fallback();
  Plan plan_;
  bool has_plan_ = false;
  TableRequest table_;
  BoardSettings settings_;  // the bench's, loaded at boot (table_.tool_radius_m is its tool_m)
  std::atomic<float> force_n_{BoardSettings{}.force_n};  // the tick's copy of settings_.force_n
  std::uint32_t reconfigurations_asked_ = 0;
  std::uint32_t reconfigurations_reported_ = 0;
  // What the tool wiped since the plan (tool R > 0), for `rewipe`: the tick hands each tool
  // point at which it pressed with a fifth of the force set-point or more (the bench's
  // measure) to the deferred work, which marks it; a sequence number tells it one is waiting.
  WipedRecord wiped_;
  std::atomic<float> pressed_x_{0.0f};
  std::atomic<float> pressed_y_{0.0f};
  std::atomic<std::uint32_t> pressed_sequence_{0};
  std::atomic<std::uint32_t> marked_sequence_{0};
  bool rewipe_requested_ = false;  // the PLAN in progress is a re-wipe's

  // The wipe's progress (docs/reliability.md, "Resume"): the first copy not completed (the
  // tick's at each wrap, the background's when a plan or a wipe starts), the plan it is of,
  // the copy retained in RAM and the one saved in flash.
  std::atomic<std::uint16_t> next_copy_{0};
  std::uint32_t plan_fingerprint_ = 0;
  RetainedProgress retained_{{}};
  WipeProgress retained_progress_{};
  std::optional<WipeProgress> saved_progress_;
  std::uint32_t progress_writes_ = 0;
  const char* progress_source_ = "none";

  std::optional<CommandReader> reader_;
  std::optional<PortConsole> reply_port_;
  Records records_;
};

}  // namespace wiper::firmware

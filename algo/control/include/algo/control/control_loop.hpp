#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/control/table_frame.hpp"
#include "algo/control/wiping_controller.hpp"
#include "algo/core/double_buffer.hpp"
#include "algo/core/status.hpp"

namespace wiper {

/// What the application asks of the control loop for one tick.
enum class LoopRequest : std::uint8_t { none, teach, hold, execute, fault_reset };

/// The board's side of the joint-torque bus as the loop drives it, one cycle at a time
/// (hal::bus::BoardLink; a concept, so that algo/ depends on nothing but Eigen): begin a cycle
/// with the link's requests, read the newest joint state and the link's verdict, send torques.
template <typename Link>
concept JointLink = requires(Link& link, const Link& view, const std::array<float, 7>& torque) {
  link.begin_cycle({.enable = true, .fault_reset = false, .hold = false, .setpoint_synced = true});
  { view.answered() } -> std::convertible_to<bool>;  ///< a fresh state arrived this cycle
  { view.active() } -> std::convertible_to<bool>;    ///< the link commands torque
  { view.fault() } -> std::convertible_to<bool>;     ///< the link's fault, latched until reset
  { view.position_rad() } -> std::convertible_to<const std::array<float, 7>&>;
  { view.velocity_rad_s() } -> std::convertible_to<const std::array<float, 7>&>;
  { view.applied_torque_nm() } -> std::convertible_to<const std::array<float, 7>&>;
  { view.sensed_torque_nm() } -> std::convertible_to<const std::array<float, 7>&>;  ///< link side
  { link.send(torque, true) } -> std::same_as<Status>;  ///< true: torque off whatever the link
};

/// What one tick did.
template <typename Scalar>
struct LoopTick {
  bool answered = false;        ///< a fresh joint state arrived
  bool law_ran = false;         ///< the link was ACTIVE and `law` is this tick's
  bool law_failed = false;      ///< the law refused the state or the bus the torque: faulted
  Status request = Status::ok;  ///< what this tick's request came to (ok without one)
  WipingTick<Scalar> law{};
};

/// The worst cost so far of each part of the loop's tick, in the units of the clock given to
/// ControlLoop::profile_with (the board's nanoseconds; instructions under QEMU -icount shift=0).
struct LoopProfile {
  enum Part : std::uint8_t {
    link,      ///< the link's cycle: the newest state received, the link state machine
    request,   ///< starting the law, the application's request (teach, hold, execute)
    law,       ///< the wiping controller's tick: kinematics, bias, executor, impedance law
    send,      ///< the command within the link's envelope, encoded and sent
    handover,  ///< the damping's double buffers: the design taken in, the next one asked for
    parts,
  };
  std::array<std::uint32_t, parts> worst{};
  std::uint32_t whole = 0;  ///< the worst tick (not the sum of the worst parts)
  std::array<std::uint32_t, parts> of_worst_tick{};  ///< the parts of that tick
};

/// The body of the board's 1 kHz control tick, the one loop the firmware runs in its tick
/// interrupt and the host simulation runs against the simulated arm: the link's cycle (the
/// newest state, the link state machine), the application's request, the wiping controller's
/// tick, and the command, within the link's envelope, back on the bus.
///
/// Faults: the link's (latched by the link until a reset), and the loop's own when the law
/// refuses a state or the bus a torque; both command no torque from that tick until a
/// fault_reset request finds the link out of FAULT. While the link does not command torque the
/// law is kept on the measured pose (the link's set-point sync), so ACTIVE resumes without a
/// jump; a wipe in progress is abandoned then. When the plan is done the law holds.
///
/// Nothing in the tick grows with the plan, the stroke or a solver's iterations: the plan is
/// prepared before it is asked for (ExecutionPlan), and the damping design on M(q) (Λ(q)
/// changes slowly) runs in background(), which the tick asks for every kDampingPeriodTicks
/// through one double buffer and takes the result of through another. Allocation-free; make it
/// static (it holds the controller).
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
class ControlLoop {
 public:
  using Controller = WipingController<Scalar, MaxKernels, MaxCopies, MaxVia>;
  using Vector = typename Controller::Vector;
  using Plan = typename Controller::Executor::Plan;
  using Tick = LoopTick<Scalar>;
  /// The tick asks for a damping design this often (and every tick until it has one).
  static constexpr std::uint32_t kDampingPeriodTicks = 10;

  /// The law for `dynamics` on `table` (WipingController::configure's errors; nothing changes
  /// on one). The loop starts over: the law restarts at the next state.
  Status configure(const typename Controller::Dynamics& dynamics, const TableFrame<Scalar>& table,
                   const ImpedanceParameters<Scalar>& parameters) {
    WIPER_TRY(controller_.configure(dynamics, table, parameters));
    started_ = false;
    synced_ = false;
    faulted_ = false;
    since_damping_request_ = kDampingPeriodTicks;
    return Status::ok;
  }

  /// A table frame (origin, normal, the plane's x axis in the base frame) and EXECUTE's normal
  /// force for the law, handed to the tick (WipingController::reconfigure), which takes them at
  /// its next cycle. Call it from the context the tick preempts. reconfiguration() says how it
  /// went.
  struct Reconfiguration {
    Eigen::Matrix<Scalar, 3, 1> origin = Eigen::Matrix<Scalar, 3, 1>::Zero();
    Eigen::Matrix<Scalar, 3, 1> normal = Eigen::Matrix<Scalar, 3, 1>::UnitZ();
    Eigen::Matrix<Scalar, 3, 1> x_axis = Eigen::Matrix<Scalar, 3, 1>::UnitX();
    Scalar normal_force_n = ImpedanceParameters<Scalar>{}.execute.normal_force_n;
  };
  void reconfigure(const Reconfiguration& change) { reconfigurations_.publish(change); }
  /// The reconfigurations the tick has taken (one per reconfigure(), newest first: two in one
  /// tick count as the newer), and the outcome of the last: ok, or TableFrame::create's and
  /// WipingController::reconfigure's errors (the law then runs as before).
  struct ReconfigurationOutcome {
    std::uint32_t taken = 0;
    Status status = Status::ok;
  };
  ReconfigurationOutcome reconfiguration() const {
    const std::uint32_t taken = reconfiguration_taken_.load(std::memory_order_acquire);
    return {taken, reconfiguration_status_.load(std::memory_order_relaxed)};
  }

  /// One cycle. `hold`: the application asks the link for HOLD (the tick overran). `plan`: what
  /// an execute request starts (prepared, and unchanged while it executes), from `first_copy`
  /// on (a resume; 0 for the whole plan). Bounded time, never waits.
  template <JointLink Link>
  const Tick& tick(Link& link, LoopRequest request, bool hold, const Plan* plan = nullptr,
                   std::size_t first_copy = 0) {
    Stopwatch watch(clock_);
    (void)controller_.take_damping(designs_, design_seen_);
    watch.lap(LoopProfile::handover);
    tick_.law_ran = false;
    tick_.law_failed = false;
    tick_.request = Status::ok;
    const bool reset = request == LoopRequest::fault_reset;
    // Torque is asked for only once the law can take over (a damping designed, the set-point on
    // the measured pose): the link's first ACTIVE cycle then runs the law as any other.
    link.begin_cycle({.enable = !reset && synced_,
                      .fault_reset = reset,
                      .hold = hold,
                      .setpoint_synced = synced_});
    tick_.answered = link.answered();
    watch.lap(LoopProfile::link);
    // A reset clears the loop's fault once the link has left FAULT: at once, or within the
    // link's window for the arm to clear its own fault (docs/bus-protocol.md, "Link states").
    if (reset) {
      reset_ticks_left_ = kResetWindowTicks;
    }
    if (reset_ticks_left_ > 0) {
      --reset_ticks_left_;
      if (!link.fault()) {
        faulted_ = false;
        reset_ticks_left_ = 0;
      }
    }
    const Vector q = vector_of(link.position_rad());
    Reconfiguration change;
    if (reconfigurations_.take(change, reconfiguration_seen_)) {
      const Result<TableFrame<Scalar>> table =
          TableFrame<Scalar>::create(change.origin, change.normal, change.x_axis);
      reconfiguration_status_.store(
          table.ok() ? controller_.reconfigure(*table, change.normal_force_n) : table.status(),
          std::memory_order_relaxed);
      reconfiguration_taken_.store(reconfiguration_seen_, std::memory_order_release);
    }
    if (!link.active() && (request == LoopRequest::teach || request == LoopRequest::execute)) {
      tick_.request = Status::invalid_state;  // they need torque; a hold is the link's own now
    }
    if (link.fault()) {
      enter_fault();
    } else if (!link.active()) {
      started_ = false;
      synced_ =
          tick_.answered && controller_.start(q, vector_of(link.applied_torque_nm())) == Status::ok;
    } else {
      if (!started_) {
        // The set-point sync of the last tick before ACTIVE started the law then.
        started_ =
            synced_ || controller_.start(q, vector_of(link.applied_torque_nm())) == Status::ok;
      }
      tick_.request = apply(request, plan, first_copy);
      watch.lap(LoopProfile::request);
      const Result<typename Controller::Tick> law =
          controller_.tick(q, vector_of(link.velocity_rad_s()), vector_of(link.sensed_torque_nm()));
      if (!law.ok()) {
        tick_.law_failed = true;
        enter_fault();
      } else {
        tick_.law = law.value();
        tick_.law_ran = true;
        if (controller_.executing() && law->execution == ExecutionState::done) {
          (void)controller_.hold_off_the_table();  // above where the last stroke ended
        }
      }
    }
    watch.lap(tick_.law_ran ? LoopProfile::law : LoopProfile::request);
    std::array<float, 7> torque{};
    if (tick_.law_ran && !faulted_) {
      for (std::size_t j = 0; j < torque.size(); ++j) {
        torque[j] = static_cast<float>(tick_.law.torque(static_cast<Eigen::Index>(j)));
      }
    }
    if (link.send(torque, faulted_) != Status::ok && !faulted_) {
      tick_.law_failed = true;  // a torque the wire refuses: none from the next tick on
      enter_fault();
    }
    watch.lap(LoopProfile::send);
    // After the command is out: Λ(q) changes slowly, so the damping follows every few ticks,
    // designed in the background.
    if (++since_damping_request_ >= kDampingPeriodTicks || !controller_.has_damping()) {
      if (tick_.answered && q.allFinite()) {
        damping_requests_.publish(controller_.damping_request(q));
        since_damping_request_ = 0;
      }
    }
    watch.lap(LoopProfile::handover);
    watch.finish(profile_);
    return tick_;
  }

  /// Times each part of every tick with `clock` (nullptr: none) and keeps the worst of each in
  /// profile(). Costs one clock read a part and one at the start.
  void profile_with(std::uint64_t (*clock)()) {
    clock_ = clock;
    profile_ = {};
  }
  const LoopProfile& profile() const { return profile_; }

  /// The background's share of the loop: the damping design the tick last asked for, handed to
  /// the tick for its next cycle. Call it from a context the tick preempts (on the board the
  /// deferred interrupt, right after the tick; on the host after each tick). Returns whether it
  /// designed one.
  bool background() {
    typename Controller::DampingRequest request;
    if (!damping_requests_.take(request, request_seen_)) {
      return false;
    }
    typename Controller::Damping designed;
    if (controller_.design_damping(request, designed) == Status::ok) {
      designs_.publish(designed);
    }
    return true;
  }

  /// Whether the tick has asked for a design background() has not taken yet.
  bool background_due() const { return damping_requests_.published() != request_seen_; }

  /// The link is ACTIVE and the law runs.
  bool started() const { return started_; }
  /// No torque until a fault_reset request finds the link out of FAULT.
  bool faulted() const { return faulted_; }
  const Controller& controller() const { return controller_; }
  const Tick& last_tick() const { return tick_; }

 private:
  // Laps of one tick, summed per part, then kept as the worst.
  class Stopwatch {
   public:
    explicit Stopwatch(std::uint64_t (*clock)()) : clock_(clock), start_(clock ? clock() : 0) {
      last_ = start_;
    }
    void lap(LoopProfile::Part part) {
      if (clock_ != nullptr) {
        const std::uint64_t now = clock_();
        spent_[part] += now - last_;
        last_ = now;
      }
    }
    void finish(LoopProfile& profile) const {
      if (clock_ == nullptr) {
        return;
      }
      for (std::size_t p = 0; p < spent_.size(); ++p) {
        profile.worst[p] = std::max(profile.worst[p], clipped(spent_[p]));
      }
      const std::uint32_t whole = clipped(last_ - start_);
      if (whole > profile.whole) {
        profile.whole = whole;
        for (std::size_t p = 0; p < spent_.size(); ++p) {
          profile.of_worst_tick[p] = clipped(spent_[p]);
        }
      }
    }

   private:
    static std::uint32_t clipped(std::uint64_t v) {
      return v < 0xFFFFFFFFu ? static_cast<std::uint32_t>(v) : 0xFFFFFFFFu;
    }
    std::uint64_t (*clock_)();
    std::uint64_t start_;
    std::uint64_t last_ = 0;
    std::array<std::uint64_t, LoopProfile::parts> spent_{};
  };

  static Vector vector_of(const std::array<float, 7>& a) {
    return Eigen::Map<const Eigen::Matrix<float, 7, 1>>(a.data()).template cast<Scalar>();
  }

  Status apply(LoopRequest request, const Plan* plan, std::size_t first_copy) {
    switch (request) {
      case LoopRequest::teach:
        return controller_.teach();
      case LoopRequest::hold:
        return controller_.hold();
      case LoopRequest::execute:
        if (plan == nullptr) {
          return Status::invalid_state;
        }
        return controller_.execute(*plan, first_copy);
      default:
        return Status::ok;
    }
  }

  void enter_fault() {
    faulted_ = true;
    started_ = false;
    synced_ = false;
  }

  Controller controller_;
  DoubleBuffer<typename Controller::DampingRequest> damping_requests_;  // tick → background
  DoubleBuffer<typename Controller::Damping> designs_;                  // background → tick
  std::uint32_t request_seen_ = 0;                                      // the background's
  std::uint32_t design_seen_ = 0;                                       // the tick's
  std::uint32_t since_damping_request_ = kDampingPeriodTicks;
  DoubleBuffer<Reconfiguration> reconfigurations_;  // background → tick
  std::uint32_t reconfiguration_seen_ = 0;          // the tick's
  std::atomic<std::uint32_t> reconfiguration_taken_{0};
  std::atomic<Status> reconfiguration_status_{Status::ok};
  std::uint64_t (*clock_)() = nullptr;
  LoopProfile profile_{};
  Tick tick_{};
  bool started_ = false;
  bool synced_ = false;
  bool faulted_ = false;
  // Ticks a reset request still waits for the link to leave FAULT (its 20-cycle window, and one
  // more for the answer to come back).
  static constexpr std::uint32_t kResetWindowTicks = 25;
  std::uint32_t reset_ticks_left_ = 0;
};

}  // namespace wiper

#pragma once

#include <Eigen/Core>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/control/wiping_controller.hpp"
#include "algo/core/point2.hpp"
#include "algo/core/status.hpp"
#include "algo/primitives/kernel_model.hpp"
#include "algo/primitives/trajectory_generator.hpp"

namespace wiper {

/// What the application asks of the control loop for one tick.
enum class LoopRequest : std::uint8_t { none, teach, hold, execute, fault_reset };

/// A plan to execute from where the tool is (WipingController::execute): the stroke's models,
/// the generator's parameters, the copies in execution order with their waypoints, the stroke's
/// phase-0 point. The spans must stay valid while the plan executes.
template <typename Scalar, std::size_t MaxKernels>
struct ExecutionOrder {
  const std::array<KernelModel<Scalar, MaxKernels>, 2>* models = nullptr;
  TrajectoryGeneratorParameters<Scalar> generator{};
  std::span<const ExecutionCopy<Scalar>> copies;
  std::span<const Point2<Scalar>> via;
  Point2<Scalar> anchor = Point2<Scalar>::Zero();
};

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
/// Allocation-free; make it static (it holds the controller).
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
class ControlLoop {
 public:
  using Controller = WipingController<Scalar, MaxKernels, MaxCopies, MaxVia>;
  using Vector = typename Controller::Vector;
  using Execution = ExecutionOrder<Scalar, MaxKernels>;
  using Tick = LoopTick<Scalar>;

  /// The law for `dynamics` on `table` (WipingController::configure's errors; nothing changes
  /// on one). The loop starts over: the law restarts at the next state.
  Status configure(const typename Controller::Dynamics& dynamics, const TableFrame<Scalar>& table,
                   const ImpedanceParameters<Scalar>& parameters) {
    WIPER_TRY(controller_.configure(dynamics, table, parameters));
    started_ = false;
    synced_ = false;
    faulted_ = false;
    return Status::ok;
  }

  /// One cycle. `hold`: the application asks the link for HOLD (the tick overran). `execution`:
  /// what an execute request starts. Bounded time, never waits.
  template <JointLink Link>
  const Tick& tick(Link& link, LoopRequest request, bool hold,
                   const Execution* execution = nullptr) {
    tick_.law_ran = false;
    tick_.law_failed = false;
    tick_.request = Status::ok;
    const bool reset = request == LoopRequest::fault_reset;
    link.begin_cycle(
        {.enable = !reset, .fault_reset = reset, .hold = hold, .setpoint_synced = synced_});
    tick_.answered = link.answered();
    if (reset && !link.fault()) {
      faulted_ = false;
    }
    const Vector q = vector_of(link.position_rad());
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
        started_ = controller_.start(q, vector_of(link.applied_torque_nm())) == Status::ok;
      }
      tick_.request = apply(request, execution);
      const Result<typename Controller::Tick> law =
          controller_.tick(q, vector_of(link.velocity_rad_s()));
      if (!law.ok()) {
        tick_.law_failed = true;
        enter_fault();
      } else {
        tick_.law = law.value();
        tick_.law_ran = true;
        if (controller_.executing() && law->execution == ExecutionState::done) {
          (void)controller_.hold();  // where the last stroke ended
        }
      }
    }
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
    // After the command is out: Λ(q) changes slowly, so the damping follows every few ticks.
    if (started_ && controller_.damping_due()) {
      (void)controller_.redesign_damping();
    }
    return tick_;
  }

  /// The link is ACTIVE and the law runs.
  bool started() const { return started_; }
  /// No torque until a fault_reset request finds the link out of FAULT.
  bool faulted() const { return faulted_; }
  const Controller& controller() const { return controller_; }
  const Tick& last_tick() const { return tick_; }

 private:
  static Vector vector_of(const std::array<float, 7>& a) {
    return Eigen::Map<const Eigen::Matrix<float, 7, 1>>(a.data()).template cast<Scalar>();
  }

  Status apply(LoopRequest request, const Execution* execution) {
    switch (request) {
      case LoopRequest::teach:
        return controller_.teach();
      case LoopRequest::hold:
        return controller_.hold();
      case LoopRequest::execute:
        if (execution == nullptr || execution->models == nullptr) {
          return Status::invalid_state;
        }
        return controller_.execute(*execution->models, execution->generator, execution->copies,
                                   execution->via, execution->anchor);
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
  Tick tick_{};
  bool started_ = false;
  bool synced_ = false;
  bool faulted_ = false;
};

}  // namespace wiper

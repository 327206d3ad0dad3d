#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>

#include "algo/control/arm_dynamics.hpp"
#include "algo/control/cartesian_impedance.hpp"
#include "algo/control/plan_executor.hpp"
#include "algo/control/table_frame.hpp"
#include "algo/control/tool_point.hpp"

namespace wiper {

/// One control tick's result.
template <typename Scalar>
struct WipingTick {
  Eigen::Matrix<Scalar, 7, 1> torque;      ///< to command
  Eigen::Matrix<Scalar, 3, 1> tool_plane;  ///< measured tool point: table x, y, height
  Point2<Scalar> desired;                  ///< the set-point in the plane (EXECUTE; the last after)
  Scalar phase;                            ///< of the current copy (EXECUTE)
  Scalar braking;                          ///< Eq. (4)'s factor (EXECUTE)
  std::uint16_t placement;   ///< copy being wiped or approached (EXECUTE; the last after)
  ExecutionState execution;  ///< done when not executing
  ImpedanceMode mode;
  bool wrapped;
  ImpedanceOutput<Scalar, 7> impedance;
};

/// The board's control law for one 1 ms tick, between the bus's receive and send: the bias
/// c(q, q̇)·q̇ + g(q), the tool's kinematics, the plan executor (in EXECUTE) mapped through the table
/// frame to a Cartesian set-point pressing into the table, and the impedance controller. The
/// damping is designed on M(q) apart from the tick (design_damping(), which only reads the
/// configuration, so the background runs it) and taken in by use_damping(); the control loop
/// schedules it (control_loop.hpp). Allocation-free; make it static.
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
class WipingController {
 public:
  using Vector = Eigen::Matrix<Scalar, 7, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Dynamics = ArmDynamics<Scalar, 7>;
  using Impedance = CartesianImpedanceController<Scalar, 7>;
  using Executor = PlanExecutor<Scalar, MaxKernels, MaxCopies, MaxVia>;
  using Tick = WipingTick<Scalar>;
  using Damping = TaskDamping<Scalar, 7>;

  /// What a damping design is for: the measured q and the gains in effect.
  struct DampingRequest {
    Vector q = Vector::Zero();
    ImpedanceGains<Scalar> gains{};  ///< K in the table frame (4 numbers, not a 6 × 6)
  };

  /// Errors of the impedance parameters pass through; non_finite_input for a NaN/Inf gravity.
  /// Nothing changes on an error.
  Status configure(const Dynamics& dynamics, const TableFrame<Scalar>& table,
                   const ImpedanceParameters<Scalar>& parameters,
                   const Vector3& gravity_world = Vector3(Scalar(0), Scalar(0), Scalar(-9.81))) {
    if (!gravity_world.allFinite()) {
      return Status::non_finite_input;
    }
    Result<Impedance> impedance = Impedance::create(dynamics.chain(), table, parameters);
    if (!impedance.ok()) {
      return impedance.status();
    }
    dynamics_ = dynamics;
    impedance_ = impedance.value();
    table_ = table;
    gravity_world_ = gravity_world;
    executing_ = false;
    started_ = false;
    return Status::ok;
  }

  /// Takes the arm over at its measured state in HOLD with the damping in use (use_damping()):
  /// the pose only, so it fits the tick. The torque ramps from `applied`. invalid_state before
  /// configure() or before a damping is in use; the impedance controller's errors pass through.
  Status start(const Vector& q, const Vector& applied) {
    if (!impedance_) {
      return Status::invalid_state;
    }
    if (!q.allFinite()) {
      return Status::non_finite_input;
    }
    WIPER_TRY(impedance_->start(q, applied, ImpedanceMode::hold));
    const CartesianTarget<Scalar> pose = impedance_->target();
    last_q_ = q;
    last_plane_ = table_->to_plane(pose.position);
    last_orientation_ = pose.orientation;
    executing_ = false;
    started_ = true;
    return Status::ok;
  }

  /// Another table and EXECUTE's normal force (the bench's `frame`, `force`) while the law is
  /// not executing: it holds on where it is (CartesianImpedanceController::retable), the plane
  /// coordinates from that table. invalid_state before configure() or while executing; the
  /// impedance controller's errors, and nothing changes on one.
  Status reconfigure(const TableFrame<Scalar>& table, Scalar normal_force_n) {
    if (!impedance_ || executing_) {
      return Status::invalid_state;
    }
    WIPER_TRY(impedance_->retable(table, normal_force_n));
    table_ = table;
    last_plane_ = table_->to_plane(impedance_->target().position);
    return Status::ok;
  }

  /// TEACH: the hand moves the tool, the orientation is held where it is now.
  Status teach() {
    if (!started_) {
      return Status::invalid_state;
    }
    WIPER_TRY(impedance_->set_mode(ImpedanceMode::teach));
    CartesianTarget<Scalar> target = impedance_->target();
    target.orientation = last_orientation_;
    target.velocity = Vector3::Zero();
    executing_ = false;
    return impedance_->set_target(target);
  }

  /// HOLD at the last measured pose.
  Status hold() {
    if (!started_) {
      return Status::invalid_state;
    }
    executing_ = false;
    return impedance_->set_mode(ImpedanceMode::hold);
  }

  /// HOLD at the wipe's end: the last measured pose lifted off the table along its normal by
  /// ImpedanceParameters::lift_at_end_m.
  Status hold_off_the_table() {
    if (!started_) {
      return Status::invalid_state;
    }
    executing_ = false;
    return impedance_->set_mode(ImpedanceMode::hold,
                                table_->normal() * impedance_->parameters().lift_at_end_m);
  }

  /// EXECUTE a prepared plan from where the tool is, from copy `first_copy` on (a resume): the
  /// executor starts there and reads the plan in place while it executes (see
  /// PlanExecutor::start for the errors; nothing changes on one). Bounded time: the plan was
  /// prepared in the background.
  Status execute(const typename Executor::Plan& plan, std::size_t first_copy = 0) {
    if (!started_) {
      return Status::invalid_state;
    }
    const Point2<Scalar> here(last_plane_.x(), last_plane_.y());
    WIPER_TRY(executor_.start(plan, here, first_copy));
    WIPER_TRY(impedance_->set_mode(ImpedanceMode::execute));
    pressing_orientation_ =
        Eigen::Quaternion<Scalar>(table_->tool_rotation_near(last_orientation_.toRotationMatrix()));
    executing_ = true;
    return Status::ok;
  }

  /// One tick from the measured q, q̇ and link-side joint torques. non_finite_input (nothing
  /// changes) for NaN/Inf; invalid_state before start().
  Result<Tick> tick(const Vector& q, const Vector& qd, const Vector& sensed) {
    if (!started_) {
      return Status::invalid_state;
    }
    if (!q.allFinite() || !qd.allFinite() || !sensed.allFinite()) {
      return Status::non_finite_input;
    }
    // One forward kinematics for the tick: the tool's pose and Jacobian and the dynamics.
    typename Dynamics::Chain::Frames frames;
    dynamics_->chain().link_frames(q, frames);
    typename Impedance::Jacobian jacobian;
    Vector3 position;
    typename Impedance::Matrix3 rotation;
    tool_point_kinematics(dynamics_->chain(), frames, impedance_->parameters().tool_length_m,
                          jacobian, position, rotation);
    const Vector3 plane = table_->to_plane(position);
    Tick out{};
    out.tool_plane = plane;
    out.execution = ExecutionState::done;
    out.braking = Scalar(1);
    // Not executing (HOLD after a plan, TEACH): the last plan's set-point and copy stand.
    out.desired = executor_.set_point();
    out.placement = static_cast<std::uint16_t>(executor_.placement());
    if (executing_) {
      const Vector3 velocity = jacobian.template topRows<3>() * qd;
      Result<ExecutionStep<Scalar>> s =
          executor_.step(Point2<Scalar>(plane.x(), plane.y()),
                         Point2<Scalar>(table_->u().dot(velocity), table_->v().dot(velocity)));
      if (!s.ok()) {
        return s.status();
      }
      out.desired = s->desired;
      out.phase = s->phase;
      out.braking = s->braking;
      out.placement = s->placement;
      out.execution = s->state;
      out.wrapped = s->wrapped;
      CartesianTarget<Scalar> target;
      // Along the normal the force presses and the stiffness is zero: the target keeps the
      // measured height, so no spring pulls while the gains change from HOLD's.
      target.position = table_->to_world(s->desired.x(), s->desired.y(), plane.z());
      target.velocity = table_->u() * s->velocity.x() + table_->v() * s->velocity.y();
      target.acceleration = table_->u() * s->acceleration.x() + table_->v() * s->acceleration.y();
      target.orientation = pressing_orientation_;
      WIPER_TRY(impedance_->set_target(target));
    }
    // c(q, q̇)·q̇ + g(q): the arm then moves as if free of its own dynamics.
    const Vector bias = dynamics_->bias(frames, qd, gravity_world_);
    WIPER_TRY(impedance_->observe_contact(qd, bias, sensed).status());
    Result<ImpedanceOutput<Scalar, 7>> law =
        impedance_->step(q, qd, bias, jacobian, position, rotation);
    if (!law.ok()) {
      return law.status();
    }
    last_plane_ = plane;
    last_orientation_ = Eigen::Quaternion<Scalar>(rotation);
    last_q_ = q;
    out.impedance = law.value();
    out.torque = law->torque;
    out.mode = impedance_->mode();
    return out;
  }

  /// What a damping designed now at `q` is for (the gains in effect; HOLD's before start()).
  DampingRequest damping_request(const Vector& q) const {
    DampingRequest request;
    request.q = q;
    if (impedance_) {
      request.gains = impedance_->design_gains();
    }
    return request;
  }

  /// D for a request on M(q) and Λ(q), and N's weight (≈ 44 500 instructions on the M4, four ticks'
  /// law). Reads only the configuration, never what the tick changes, so the background runs
  /// it while ticks preempt it. invalid_state before configure(); the design's errors pass
  /// through (`out` untouched).
  Status design_damping(const DampingRequest& request, Damping& out) const {
    if (!impedance_ || !dynamics_) {
      return Status::invalid_state;
    }
    if (!request.q.allFinite()) {
      return Status::non_finite_input;
    }
    typename Dynamics::MassMatrix mass;
    dynamics_->mass_matrix(request.q, mass);
    return impedance_->design_damping(request.q, mass, request.gains, out);
  }

  /// The law uses `damping` from the next tick (and start() needs one). invalid_state before
  /// configure(); non_finite_input (nothing changes) for NaN/Inf.
  Status use_damping(const Damping& damping) {
    if (!impedance_) {
      return Status::invalid_state;
    }
    return impedance_->use_damping(damping);
  }

  /// The newest design in `designs` after `seen` (CartesianImpedanceController::take_damping):
  /// the tick's way in. False before configure() or when nothing newer came.
  bool take_damping(const DoubleBuffer<Damping>& designs, std::uint32_t& seen) {
    return impedance_ && impedance_->take_damping(designs, seen);
  }

  /// Designs at the last tick's q and uses it at once: for single-threaded callers (tests).
  Status redesign_damping() {
    Damping designed;
    WIPER_TRY(design_damping(damping_request(last_q_), designed));
    return use_damping(designed);
  }

  bool has_damping() const { return impedance_ && impedance_->has_damping(); }
  bool executing() const { return executing_; }
  const Executor& executor() const { return executor_; }
  const Impedance& impedance() const { return *impedance_; }
  const TableFrame<Scalar>& table() const { return *table_; }

 private:
  std::optional<Dynamics> dynamics_;
  std::optional<Impedance> impedance_;
  std::optional<TableFrame<Scalar>> table_;
  Executor executor_;
  Vector3 gravity_world_ = Vector3::Zero();
  Vector3 last_plane_ = Vector3::Zero();
  Vector last_q_ = Vector::Zero();
  Eigen::Quaternion<Scalar> last_orientation_ = Eigen::Quaternion<Scalar>::Identity();
  Eigen::Quaternion<Scalar> pressing_orientation_ = Eigen::Quaternion<Scalar>::Identity();
  bool executing_ = false;
  bool started_ = false;
};

}  // namespace wiper

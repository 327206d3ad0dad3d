#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "algo/control/contact_force_observer.hpp"
#include "algo/control/damping_design.hpp"
#include "algo/control/impedance_parameters.hpp"
#include "algo/control/kinematic_chain.hpp"
#include "algo/control/normal_force_loop.hpp"
#include "algo/control/table_frame.hpp"
#include "algo/control/tool_point.hpp"
#include "algo/control/torque_limiter.hpp"
#include "algo/core/double_buffer.hpp"
#include "algo/core/result.hpp"

namespace wiper {

/// Where the tool should be: position and velocity in the base frame, orientation as a unit
/// quaternion (either sign).
template <typename Scalar>
struct CartesianTarget {
  Eigen::Matrix<Scalar, 3, 1> position = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Eigen::Matrix<Scalar, 3, 1> velocity = Eigen::Matrix<Scalar, 3, 1>::Zero();
  /// Fed forward through Λ(q) (the task inertia), so a moving set-point is followed without a
  /// spring having to stretch first, and the arm's inertial coupling does not press the table.
  Eigen::Matrix<Scalar, 3, 1> acceleration = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Eigen::Quaternion<Scalar> orientation = Eigen::Quaternion<Scalar>::Identity();
};

/// One control cycle's result.
template <typename Scalar, int Joints>
struct ImpedanceOutput {
  Eigen::Matrix<Scalar, Joints, 1> torque;    ///< to command (limited)
  Eigen::Matrix<Scalar, 3, 1> tool_position;  ///< measured, base frame
  Eigen::Matrix<Scalar, 3, 1> tool_velocity;  ///< measured, base frame
  Scalar normal_force_n;                      ///< the pressing force commanded this cycle
  Scalar estimated_normal_force_n;            ///< the table's push, from the joint torques
  NormalForceCorrection<Scalar> force_loop;   ///< what the outer force loop added
  bool position_error_clipped = false;
  bool orientation_error_clipped = false;
  bool joint_limit_active = false;
  bool normal_guard_active = false;
  TorqueLimitReport limits;
};

/// D designed on the task inertia Λ(q) for a stiffness (CartesianImpedanceController::
/// design_damping), that Λ, which also feeds the set-point's and the bias acceleration
/// forward, the null-space projectors' parts and the contact force observer's rows at the same
/// q: all change slowly with q, so the tick takes them from a design a few milliseconds old.
template <typename Scalar, int Joints>
struct TaskDamping {
  Eigen::Matrix<Scalar, 6, 6> damping = Eigen::Matrix<Scalar, 6, 6>::Zero();
  /// Λ: the set-point's acceleration and the bias acceleration J̇·q̇ go through it.
  Eigen::Matrix<Scalar, 6, 6> inertia = Eigen::Matrix<Scalar, 6, 6>::Zero();
  /// Λ·J·M⁻¹, EXECUTE's null-space projector's task rows (dynamically consistent), formed
  /// here so the tick pays one 6×7 product.
  Eigen::Matrix<Scalar, 6, Joints> projector_rows = Eigen::Matrix<Scalar, 6, Joints>::Zero();
  /// (J·Jᵀ + λ²I)⁻¹: HOLD's and TEACH's projector's weight, as the hand has always felt it.
  Eigen::Matrix<Scalar, 6, 6> projector_weight = Eigen::Matrix<Scalar, 6, 6>::Zero();
  ContactForceRows<Scalar, Joints> contact;
};

/// Cartesian impedance control of a torque-controlled arm (the paper's [1]; notes §1.2):
///   τ = Jᵀ(K·e + D·(ẋ_d − ẋ) + Λ·(ẍ_d − J̇·q̇) + F_ff) + N·τ₀ + τ_limits + c(q, q̇) + g(q),
/// F_ff = −(F_n + ΔF)·n pressing into the table, ΔF an outer PI loop on the contact force
/// estimated from the joint torques (observe_contact(); NormalForceLoop), in EXECUTE,
/// e = [p_d − p; 2·vec(q_d·q⁻¹)] (hemisphere-corrected, so q_d and −q_d give the same τ), K and
/// D from the mode's gains in the table frame, D by double diagonalisation on Λ(q) plus a floor,
/// N the null-space projector of the posture torque τ₀: in EXECUTE the dynamically consistent
/// I − Jᵀ·Λ·J·M⁻¹ (Λ from (J·M⁻¹·Jᵀ + λ²I)⁻¹), in HOLD and TEACH the damped I − Jᵀ(J·Jᵀ +
/// λ²I)⁻¹J (Λ, D and N's parts from the last damping design, at a lower rate than the law). The
/// bias acceleration J̇·q̇ is fed in EXECUTE only, and only EXECUTE's rate limit keeps the
/// torque's direction (docs/arm-control.md, "Inclined and vertical surfaces"). Gains
/// are filtered toward the mode's, the error is clipped, joints near a limit are pushed back,
/// the normal force fades with approach speed, and the torque limiter has the last word.
/// Allocation-free; the bias c + g and M(q) come from
/// the caller's dynamics model.
template <typename Scalar, int Joints>
class CartesianImpedanceController {
 public:
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using MassMatrix = Eigen::Matrix<Scalar, Joints, Joints>;
  using Jacobian = Eigen::Matrix<Scalar, 6, Joints>;
  using Quaternion = Eigen::Quaternion<Scalar>;
  using Chain = KinematicChain<Scalar, Joints>;
  using Output = ImpedanceOutput<Scalar, Joints>;
  using Observer = ContactForceObserver<Scalar, Joints>;

  /// Errors of the parameters (ImpedanceParameters::validate) pass through.
  static Result<CartesianImpedanceController> create(
      const Chain& chain, const TableFrame<Scalar>& table,
      const ImpedanceParameters<Scalar>& parameters) {
    WIPER_TRY(parameters.validate());
    Vector torque_max;
    for (int i = 0; i < Joints; ++i) {
      torque_max(i) = chain.model().torque_max_nm[static_cast<std::size_t>(i)];
    }
    Result<TorqueLimiter<Scalar, Joints>> limiter =
        TorqueLimiter<Scalar, Joints>::create(torque_max, parameters.torque_step_max_nm);
    if (!limiter.ok()) {
      return limiter.status();
    }
    Result<Observer> observer =
        Observer::create(parameters.force_observer_time_constant_s, parameters.control_period_s);
    if (!observer.ok()) {
      return observer.status();
    }
    Result<NormalForceLoop<Scalar>> force_loop =
        NormalForceLoop<Scalar>::create(parameters.force_loop, parameters.control_period_s);
    if (!force_loop.ok()) {
      return force_loop.status();
    }
    return CartesianImpedanceController(chain, table, parameters, limiter.value(), observer.value(),
                                        force_loop.value());
  }

  /// Takes over the arm at its measured state: the target becomes the current pose, the
  /// posture of the null space the current q, the gains the mode's (no filtering at start: the
  /// torque ramps from `applied` by the limiter), the damping designed on `mass`.
  /// non_finite_input / degenerate_input (nothing changes) for bad inputs.
  Status start(const Vector& q, const MassMatrix& mass, const Vector& applied, ImpedanceMode mode) {
    if (!q.allFinite() || !mass.allFinite() || !applied.allFinite()) {
      return Status::non_finite_input;
    }
    TaskDamping<Scalar, Joints> designed;
    WIPER_TRY(design_damping(q, mass, stiffness_matrix(parameters_.gains(mode)), designed));
    WIPER_TRY(use_damping(designed));
    return start(q, applied, mode);
  }

  /// The same with the damping already in use (use_damping(), designed elsewhere, e.g. in the
  /// background): the 1 ms tick then only computes the pose. invalid_state before a damping is
  /// in use; non_finite_input (nothing changes) for NaN/Inf.
  Status start(const Vector& q, const Vector& applied, ImpedanceMode mode) {
    if (!q.allFinite() || !applied.allFinite()) {
      return Status::non_finite_input;
    }
    if (!has_damping_) {
      return Status::invalid_state;
    }
    WIPER_TRY(limiter_.restart_from(applied));
    gains_ = parameters_.gains(mode);
    mode_ = mode;
    posture_ = q;
    target_ = pose_of(q);
    has_last_twist_ = false;
    observer_.restart();
    force_loop_.restart();
    estimate_ = Scalar(0);
    started_ = true;
    return Status::ok;
  }

  /// Switches the mode; the gains follow through the filter. HOLD holds the last measured pose
  /// (velocity zero), moved by `hold_offset_m` (a lift off the table). invalid_state before
  /// start(); non_finite_input for NaN/Inf in the offset (nothing changes).
  Status set_mode(ImpedanceMode mode, const Vector3& hold_offset_m = Vector3::Zero()) {
    if (!started_) {
      return Status::invalid_state;
    }
    if (!hold_offset_m.allFinite()) {
      return Status::non_finite_input;
    }
    if (mode == ImpedanceMode::hold && mode_ != ImpedanceMode::hold) {
      target_.position = last_position_ + hold_offset_m;
      target_.velocity = Vector3::Zero();
      target_.orientation = last_orientation_;
    }
    mode_ = mode;
    return Status::ok;
  }

  /// Replaces the set-point. non_finite_input / degenerate_input (a quaternion far from unit
  /// length) and nothing changes; invalid_state in HOLD (it holds) or before start().
  Status set_target(const CartesianTarget<Scalar>& target) {
    if (!started_ || mode_ == ImpedanceMode::hold) {
      return Status::invalid_state;
    }
    if (!target.position.allFinite() || !target.velocity.allFinite() ||
        !target.acceleration.allFinite() || !target.orientation.coeffs().allFinite()) {
      return Status::non_finite_input;
    }
    const Scalar norm = target.orientation.norm();
    if (!(norm > Scalar(0.5) && norm < Scalar(1.5))) {
      return Status::degenerate_input;
    }
    target_ = target;
    target_.orientation.coeffs() /= norm;
    return Status::ok;
  }

  /// Redesigns D for the current gains on the task inertia Λ = (J·M⁻¹·Jᵀ)⁻¹ and uses it. Λ
  /// changes slowly: call it at a lower rate than step(). Errors as below (D unchanged).
  Status design_damping(const Vector& q, const MassMatrix& mass) {
    TaskDamping<Scalar, Joints> designed;
    WIPER_TRY(design_damping(q, mass, stiffness_matrix(), designed));
    return use_damping(designed);
  }

  /// The same for `gains` (K in the table frame, as the modes give it).
  Status design_damping(const Vector& q, const MassMatrix& mass,
                        const ImpedanceGains<Scalar>& gains,
                        TaskDamping<Scalar, Joints>& out) const {
    return design_damping(q, mass, stiffness_matrix(gains), out);
  }

  /// Designs D for `stiffness` on Λ(q) = (J·M⁻¹·Jᵀ + λ²I)⁻¹ (regularised near singularities) by
  /// double diagonalisation. Reads only the configuration (chain, parameters), never the state
  /// the tick changes, so the background may run it while the tick runs. non_finite_input /
  /// degenerate_input (`out` untouched) for a bad M, pose or stiffness.
  Status design_damping(const Vector& q, const MassMatrix& mass, const Matrix6& stiffness,
                        TaskDamping<Scalar, Joints>& out) const;

  /// The law uses `designed` from the next step on (also before start()). non_finite_input
  /// (nothing changes) for NaN/Inf.
  Status use_damping(const TaskDamping<Scalar, Joints>& designed) {
    if (!finite(designed)) {
      return Status::non_finite_input;
    }
    design_ = designed;
    has_damping_ = true;
    return Status::ok;
  }

  /// The gains a damping designed now is for: those in effect, HOLD's before start().
  ImpedanceGains<Scalar> design_gains() const {
    return started_ ? gains_ : parameters_.gains(ImpedanceMode::hold);
  }

  /// The tick's way in: the newest design published to `designs` after the one `seen` names,
  /// straight into the law (one copy, no check: design_damping checked it), used from the next
  /// step. False when nothing newer came.
  bool take_damping(const DoubleBuffer<TaskDamping<Scalar, Joints>>& designs, std::uint32_t& seen) {
    if (!designs.take(design_, seen)) {
      return false;
    }
    has_damping_ = true;
    return true;
  }

  bool has_damping() const { return has_damping_; }
  /// Another table and EXECUTE's normal force set-point, outside EXECUTE (the bench's `frame`,
  /// `force`): the target pose stays where it is in the base frame, the pressing direction and
  /// the force follow from the next step. invalid_state in EXECUTE; non_finite_input, and
  /// out_of_range for a negative force; nothing changes on an error.
  Status retable(const TableFrame<Scalar>& table, Scalar normal_force_n) {
    if (started_ && mode_ == ImpedanceMode::execute) {
      return Status::invalid_state;
    }
    if (!is_finite(normal_force_n)) {
      return Status::non_finite_input;
    }
    if (normal_force_n < Scalar(0)) {
      return Status::out_of_range;
    }
    table_ = table;
    parameters_.execute.normal_force_n = normal_force_n;
    return Status::ok;
  }

  /// The contact force observer's tick, before step(): the measured q̇, the bias c(q, q̇)·q̇ +
  /// g(q) at this q and the link-side torque sensors. Returns the estimate F̂_n, which the next
  /// step() regulates in EXECUTE. non_finite_input (the estimate unchanged) for NaN/Inf;
  /// invalid_state before a damping is in use (its rows come with it).
  Result<Scalar> observe_contact(const Vector& qd, const Vector& bias, const Vector& sensed) {
    if (!has_damping_) {
      return Status::invalid_state;
    }
    if (!qd.allFinite() || !bias.allFinite() || !sensed.allFinite()) {
      return Status::non_finite_input;
    }
    estimate_ = observer_.update(design_.contact, qd, bias, sensed);
    return estimate_;
  }

  /// One cycle from the measured q, q̇ and the bias c(q, q̇)·q̇ + g(q). non_finite_input (nothing
  /// changes, the last torque stands) for NaN/Inf; invalid_state before start().
  Result<Output> step(const Vector& q, const Vector& qd, const Vector& bias);

  /// The same with the tool's kinematics at q already computed (tool_kinematics()), so a
  /// caller that needs them too pays for them once.
  Result<Output> step(const Vector& q, const Vector& qd, const Vector& bias,
                      const Jacobian& jacobian, const Vector3& position, const Matrix3& rotation);

  /// The tool pose at q (position and orientation of the controlled point).
  CartesianTarget<Scalar> pose_of(const Vector& q) const {
    Jacobian jacobian;
    CartesianTarget<Scalar> pose;
    Matrix3 rotation;
    tool_kinematics(q, jacobian, pose.position, rotation);
    pose.orientation = Quaternion(rotation);
    return pose;
  }

  /// The task Jacobian, position and orientation at the tool point.
  void tool_kinematics(const Vector& q, Jacobian& jacobian, Vector3& position,
                       Matrix3& rotation) const {
    tool_point_kinematics(chain_, q, parameters_.tool_length_m, jacobian, position, rotation);
  }

  ImpedanceMode mode() const { return mode_; }
  const ImpedanceGains<Scalar>& gains() const { return gains_; }
  const CartesianTarget<Scalar>& target() const { return target_; }
  const Matrix6& damping() const { return design_.damping; }
  const TableFrame<Scalar>& table() const { return table_; }
  const ImpedanceParameters<Scalar>& parameters() const { return parameters_; }
  const Vector& torque() const { return limiter_.output(); }
  /// Restarts the torque ramp from what the joints apply (after the bus held them).
  Status restart_torque_from(const Vector& applied) { return limiter_.restart_from(applied); }

 private:
  CartesianImpedanceController(const Chain& chain, const TableFrame<Scalar>& table,
                               const ImpedanceParameters<Scalar>& parameters,
                               const TorqueLimiter<Scalar, Joints>& limiter,
                               const Observer& observer, const NormalForceLoop<Scalar>& force_loop)
      : chain_(chain),
        table_(table),
        parameters_(parameters),
        limiter_(limiter),
        observer_(observer),
        force_loop_(force_loop) {
    axes_.col(0) = table.u();
    axes_.col(1) = table.v();
    axes_.col(2) = table.normal();
  }

  static bool finite(const TaskDamping<Scalar, Joints>& design) {
    return design.damping.allFinite() && design.inertia.allFinite() &&
           design.projector_rows.allFinite() && design.contact.force.allFinite() &&
           design.contact.inertia.allFinite();
  }

  // The observer's rows: r = Jᵀ·(J·Jᵀ + μ²I)⁻¹·[n; 0], so r·Jᵀ·F = n·F for a force F at the
  // tool, and M·r. μ is small (the plan keeps the arm well away from singular poses: the
  // pseudo-inverse's λ would bias the estimate by λ²/σ², about 3 % at σ = 0.3 m).
  Status contact_rows(const Jacobian& jacobian, const MassMatrix& mass,
                      ContactForceRows<Scalar, Joints>& out) const {
    constexpr Scalar kRegularisation = Scalar(1e-4);  // μ², m²
    Matrix6 jjt = jacobian * jacobian.transpose();
    jjt.diagonal().array() += kRegularisation;
    const Eigen::LLT<Matrix6> cholesky(jjt);
    if (cholesky.info() != Eigen::Success) {
      return Status::degenerate_input;
    }
    Vector6 normal = Vector6::Zero();
    normal.template head<3>() = table_.normal();
    out.force = jacobian.transpose() * cholesky.solve(normal);
    out.inertia = mass * out.force;
    return Status::ok;
  }

  static Vector3 clip(const Vector3& v, Scalar limit, bool& clipped) {
    const Scalar norm = v.norm();
    clipped = norm > limit;
    return clipped ? Vector3(v * (limit / norm)) : v;
  }

  // K in the base frame: the table-frame diagonal rotated by A = [u v n]; rotation isotropic.
  Matrix6 stiffness_matrix() const { return stiffness_matrix(gains_); }
  Matrix6 stiffness_matrix(const ImpedanceGains<Scalar>& gains) const {
    Matrix6 k = Matrix6::Zero();
    k.template block<3, 3>(0, 0) = axes_ * gains.stiffness_n_m.asDiagonal() * axes_.transpose();
    k.template block<3, 3>(3, 3).diagonal().setConstant(gains.rotational_stiffness_nm_rad);
    return k;
  }

  // F_ff = −(F_n + ΔF)·n, ΔF the force loop's (EXECUTE only), faded by the approach speed
  // toward the table; below the table plane by more than the allowed depth a spring pushes back
  // instead (contact lost, the table is not there).
  Vector3 pressing_force(const Vector3& position, const Vector3& velocity, Output& out) {
    const Vector3& n = table_.normal();
    const Scalar approach = -n.dot(velocity);
    const Scalar depth = -n.dot(position - table_.origin());
    // The last landing_height_m over the table's plane the guard's speeds fall to
    // landing_speed_fraction of theirs: the tool lands slower than it approaches.
    const Scalar height = -depth;
    Scalar near = height / parameters_.landing_height_m;
    near = near < Scalar(0) ? Scalar(0) : (near > Scalar(1) ? Scalar(1) : near);
    const Scalar slow = parameters_.landing_speed_fraction +
                        (Scalar(1) - parameters_.landing_speed_fraction) * near;
    const Scalar soft = parameters_.normal_speed_soft_m_s * slow;
    const Scalar guard = parameters_.normal_speed_guard_m_s * slow;
    Scalar fade = Scalar(1);
    if (approach > soft) {
      fade = (guard - approach) / (guard - soft);
      fade = fade < Scalar(0) ? Scalar(0) : fade;
      out.normal_guard_active = true;
    }
    out.estimated_normal_force_n = estimate_;
    if (mode_ == ImpedanceMode::execute) {
      out.force_loop = force_loop_.update(gains_.normal_force_n, estimate_);
    } else {
      force_loop_.restart();
    }
    Vector3 force = -n * ((gains_.normal_force_n + out.force_loop.force_n) * fade);
    if (depth > parameters_.normal_depth_max_m) {
      force =
          n * (parameters_.normal_depth_stiffness_n_m * (depth - parameters_.normal_depth_max_m));
      out.normal_guard_active = true;
    }
    out.normal_force_n = -n.dot(force);
    // On the table, more damping along n than in the air (ImpedanceParameters::
    // contact_damping_n_s_m); normal_force_n stays the pressing force alone.
    if (out.force_loop.in_contact) {
      force -= n * (parameters_.contact_damping_n_s_m * n.dot(velocity));
    }
    return force;
  }

  // Inside `zone` of a limit, a torque away from it rising linearly to the maximum (CRISP).
  Vector joint_limit_torque(const Vector& q, bool& active) const {
    Vector tau = Vector::Zero();
    active = false;
    const Scalar zone = parameters_.joint_limit_zone_rad;
    if (!(zone > Scalar(0))) {
      return tau;
    }
    for (int i = 0; i < Joints; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Scalar to_low = q(i) - chain_.model().position_min_rad[k];
      const Scalar to_high = chain_.model().position_max_rad[k] - q(i);
      if (to_low < zone) {
        const Scalar depth = to_low < Scalar(0) ? Scalar(1) : Scalar(1) - to_low / zone;
        tau(i) += parameters_.joint_limit_torque_max_nm * depth;
        active = true;
      }
      if (to_high < zone) {
        const Scalar depth = to_high < Scalar(0) ? Scalar(1) : Scalar(1) - to_high / zone;
        tau(i) -= parameters_.joint_limit_torque_max_nm * depth;
        active = true;
      }
    }
    return tau;
  }

  Chain chain_;
  TableFrame<Scalar> table_;
  ImpedanceParameters<Scalar> parameters_;
  TorqueLimiter<Scalar, Joints> limiter_;
  Observer observer_;
  NormalForceLoop<Scalar> force_loop_;
  Scalar estimate_ = Scalar(0);  // F̂_n, the last observe_contact()
  Matrix3 axes_ = Matrix3::Identity();
  ImpedanceMode mode_ = ImpedanceMode::hold;
  ImpedanceGains<Scalar> gains_{};
  TaskDamping<Scalar, Joints> design_;  // D, Λ and N's weight of the last damping design
  CartesianTarget<Scalar> target_{};
  Vector posture_ = Vector::Zero();
  Vector3 last_position_ = Vector3::Zero();
  Vector6 last_twist_ = Vector6::Zero();  // J·q̇ of the last tick, and its q̇: J̇·q̇'s difference
  Vector last_qd_ = Vector::Zero();
  bool has_last_twist_ = false;
  Quaternion last_orientation_ = Quaternion::Identity();
  bool has_damping_ = false;
  bool started_ = false;
};

template <typename Scalar, int Joints>
auto CartesianImpedanceController<Scalar, Joints>::step(const Vector& q, const Vector& qd,
                                                        const Vector& bias,
                                                        const Jacobian& jacobian,
                                                        const Vector3& position,
                                                        const Matrix3& rotation) -> Result<Output> {
  if (!started_) {
    return Status::invalid_state;
  }
  if (!q.allFinite() || !qd.allFinite() || !bias.allFinite() || !jacobian.allFinite() ||
      !position.allFinite() || !rotation.allFinite()) {
    return Status::non_finite_input;
  }
  const ImpedanceGains<Scalar> gains_before = gains_;
  const NormalForceLoop<Scalar> force_loop_before = force_loop_;
  gains_.approach(parameters_.gains(mode_), parameters_.gain_filter);

  const Vector6 twist = jacobian * qd;
  Output out{};
  out.tool_position = position;
  out.tool_velocity = twist.template head<3>();

  // e: position error and the sign-safe quaternion error, both clipped.
  Vector6 error;
  error.template head<3>() = clip(target_.position - position, parameters_.position_error_max_m,
                                  out.position_error_clipped);
  const Quaternion current(rotation);
  Quaternion difference = target_.orientation * current.conjugate();
  if (difference.w() < Scalar(0)) {
    difference.coeffs() = -difference.coeffs();
  }
  error.template tail<3>() = clip(Scalar(2) * difference.vec(), parameters_.orientation_error_max,
                                  out.orientation_error_clipped);

  Vector6 velocity_error;
  velocity_error.template head<3>() = target_.velocity - twist.template head<3>();
  velocity_error.template tail<3>() = -twist.template tail<3>();

  // Λ·(ẍ_d − J̇·q̇): c(q, q̇) is compensated in joint space, which leaves the tool point the
  // acceleration J̇·q̇ the moving joints give it with q̈ = 0 (Khatib's operational-space bias).
  // Along the normal there is no spring to take it up: on a steep surface, where the arm's
  // joints swing across the stroke, it pressed or lifted the tool by a few newtons. J̇·q̇ by the
  // backward difference of the Jacobian on the last tick's q̇: (J·q̇_last − J_last·q̇_last)/Δt,
  // which differs from J̇·q̇ by J̇·q̈·Δt and keeps 13 numbers, not J_last's 42 (none on the first
  // tick after start()). In
  // EXECUTE only, where the law moves the tool along a set-point: in TEACH it made the hand
  // feel the arm pull toward straight lines (the guided stroke 4.6 cm RMS off the hand's).
  Vector6 feed_acceleration = Vector6::Zero();
  if (has_last_twist_ && mode_ == ImpedanceMode::execute) {
    feed_acceleration = (last_twist_ - jacobian * last_qd_) / parameters_.control_period_s;
  }
  feed_acceleration.template head<3>() += target_.acceleration;
  Vector6 wrench = design_.damping * velocity_error + design_.inertia * feed_acceleration;
  // K·e + D_floor·ė without forming either 6×6: both are diag(k) in the table frame A = [u v
  // n] for the translation and isotropic for the rotation.
  const Vector3 in_table =
      gains_.stiffness_n_m.cwiseProduct(axes_.transpose() * error.template head<3>()) +
      gains_.damping_floor_n_s_m.cwiseProduct(axes_.transpose() *
                                              velocity_error.template head<3>());
  wrench.template head<3>() += axes_ * in_table;
  wrench.template tail<3>() +=
      gains_.rotational_stiffness_nm_rad * error.template tail<3>() +
      gains_.rotational_damping_floor_nm_s_rad * velocity_error.template tail<3>();

  // τ₀ = K_n(q_n − q) − D_n·q̇, projected. In EXECUTE dynamically consistently (Khatib): N·τ₀ =
  // τ₀ − Jᵀ·Λ·J·M⁻¹·τ₀, so the posture torque gives the tool point no acceleration and a table
  // under it feels nothing; the projector of J·Jᵀ + λ²I did not: where the arm's smallest
  // singular value is near λ = 0.05 its leak pressed or lifted the tool by up to 5 N (a
  // window's upper half). In HOLD and TEACH that projector stays, as the hand has always felt
  // the arm: with the other the firmware in the loop learnt another stroke from the same hand.
  // Both parts from the damping's design (a few ms old: they move little meanwhile).
  const Vector posture = parameters_.nullspace_stiffness_nm_rad * (posture_ - q) -
                         parameters_.nullspace_damping_nm_s_rad * qd;
  const Vector6 task_part = mode_ == ImpedanceMode::execute
                                ? Vector6(design_.projector_rows * posture)
                                : Vector6(design_.projector_weight * (jacobian * posture));
  Vector nullspace = posture - jacobian.transpose() * task_part;
  const Scalar nullspace_peak = nullspace.cwiseAbs().maxCoeff();
  if (nullspace_peak > parameters_.nullspace_torque_max_nm) {
    nullspace *= parameters_.nullspace_torque_max_nm / nullspace_peak;
  }

  wrench.template head<3>() += pressing_force(position, twist.template head<3>(), out);
  const Vector requested = jacobian.transpose() * wrench + nullspace +
                           joint_limit_torque(q, out.joint_limit_active) + bias;
  // EXECUTE keeps the torque's direction through the rate limit; HOLD and TEACH let each joint
  // reach its weight as fast as allowed (RateLimit).
  const Status limited = limiter_.limit(
      requested, out.limits,
      mode_ == ImpedanceMode::execute ? RateLimit::keep_direction : RateLimit::per_joint);
  if (limited != Status::ok) {
    gains_ = gains_before;  // a NaN from a degenerate pose: nothing changes
    force_loop_ = force_loop_before;
    return limited;
  }
  last_position_ = position;
  last_orientation_ = current;
  last_twist_ = twist;
  last_qd_ = qd;
  has_last_twist_ = true;
  out.torque = limiter_.output();
  return out;
}

template <typename Scalar, int Joints>
auto CartesianImpedanceController<Scalar, Joints>::step(const Vector& q, const Vector& qd,
                                                        const Vector& bias) -> Result<Output> {
  if (!q.allFinite()) {
    return Status::non_finite_input;
  }
  Jacobian jacobian;
  Vector3 position;
  Matrix3 rotation;
  tool_kinematics(q, jacobian, position, rotation);
  return step(q, qd, bias, jacobian, position, rotation);
}

template <typename Scalar, int Joints>
Status CartesianImpedanceController<Scalar, Joints>::design_damping(
    const Vector& q, const MassMatrix& mass, const Matrix6& stiffness,
    TaskDamping<Scalar, Joints>& out) const {
  if (!q.allFinite() || !mass.allFinite() || !stiffness.allFinite()) {
    return Status::non_finite_input;
  }
  const Eigen::LLT<MassMatrix> mass_cholesky(mass);
  if (mass_cholesky.info() != Eigen::Success) {
    return Status::degenerate_input;
  }
  Jacobian jacobian;
  Vector3 position;
  Matrix3 rotation;
  tool_kinematics(q, jacobian, position, rotation);
  const Eigen::Matrix<Scalar, Joints, 6> solved = mass_cholesky.solve(jacobian.transpose());
  Matrix6 inverse_inertia = jacobian * solved;
  inverse_inertia.diagonal().array() +=
      parameters_.pseudo_inverse_damping * parameters_.pseudo_inverse_damping;
  const Eigen::LLT<Matrix6> inertia_cholesky(inverse_inertia);
  if (inertia_cholesky.info() != Eigen::Success) {
    return Status::degenerate_input;
  }
  const Matrix6 inertia = inertia_cholesky.solve(Matrix6::Identity());
  Matrix6 designed;
  WIPER_TRY(
      (DampingDesign<Scalar, 6>::design(stiffness, inertia, parameters_.damping_ratio, designed)));
  // J·Jᵀ + λ²I is symmetric positive definite: Cholesky, no pivoting.
  Matrix6 jjt = jacobian * jacobian.transpose();
  jjt.diagonal().array() += parameters_.pseudo_inverse_damping * parameters_.pseudo_inverse_damping;
  const Eigen::LLT<Matrix6> jjt_cholesky(jjt);
  if (jjt_cholesky.info() != Eigen::Success) {
    return Status::degenerate_input;
  }
  TaskDamping<Scalar, Joints> result;
  result.damping = designed;
  result.projector_weight = jjt_cholesky.solve(Matrix6::Identity());
  result.inertia = inertia;
  result.projector_rows = inertia * solved.transpose();
  WIPER_TRY(contact_rows(jacobian, mass, result.contact));
  // Checked here, in the background, so that the tick takes a design as it is (take_damping).
  if (!finite(result)) {
    return Status::degenerate_input;
  }
  out = result;
  return Status::ok;
}

// On the host these compile once, in algo/control/src/ (float and double), and every other
// translation unit links them: each would otherwise compile the same decompositions again.
// The board builds instantiate them where used (the code the size and tick budgets measure).
#ifdef WIPER_ALGO_CONTROL_INSTANCES
extern template class CartesianImpedanceController<float, 7>;
extern template class CartesianImpedanceController<double, 7>;
#endif

}  // namespace wiper

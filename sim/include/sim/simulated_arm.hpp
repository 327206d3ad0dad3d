#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "algo/control/arm_dynamics.hpp"
#include "algo/control/tool_point.hpp"
#include "algo/core/result.hpp"
#include "hal/mock/joint_plant.hpp"

namespace wiper::sim {

/// How the simulated arm and its world behave. Values are plausible for an LWR with a sponge;
/// the model's simplifications are listed on SimulatedArm.
struct SimulatedArmParameters {
  double tool_length_m = 0.05;  ///< the tool point on the flange's z axis (touches the table)
  std::array<double, hal::bus::kJoints> viscous_friction_nm_s{0.5, 0.5, 0.3, 0.3, 0.2, 0.2, 0.1};
  std::array<double, hal::bus::kJoints> coulomb_friction_nm{0.3, 0.3, 0.2, 0.2, 0.1, 0.1, 0.05};
  double coulomb_velocity_rad_s = 0.05;  ///< Coulomb friction is smoothed below this speed
  double table_stiffness_n_m = 20000.0;  ///< the sponge pressed into the table, along n
  double table_damping_n_s_m = 200.0;
  double table_friction = 0.3;                ///< Coulomb μ in the plane
  double table_friction_velocity_m_s = 0.01;  ///< smoothing of the friction's direction
  int substeps = 4;                           ///< integration steps per advance()
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
};

/// A 7-joint rigid-body arm behind the simulated joints: M(q)·q̈ + C(q, q̇)·q̇ + g(q) = τ_motor −
/// τ_friction + J_toolᵀ·F, with F the table's contact force and an outside force at the tool
/// (a hand guiding it, a push). Semi-implicit Euler with `substeps` steps per cycle, double
/// precision, deterministic (no clock, no randomness). The link-side torque sensors read
/// τ_motor − τ_friction (the drive's friction is on the motor's side of the sensor, as in the
/// LWR's joints), averaged over the cycle.
///
/// Simplifications: the links are rigid (no joint elasticity, no motor dynamics or torque
/// loop: the commanded torque is applied); the joints have no hard stops; friction is viscous
/// plus smoothed Coulomb per joint; the table is an infinite plane touched only at the tool
/// point (spring-damper along n, no adhesion, smoothed Coulomb friction in the plane); the
/// inertia table is the arm model's (for the LWR4 an estimate, see arm_models.hpp) with the
/// drives' rotor inertia the dynamics were given (ArmDynamics::set_rotor_inertia).
class SimulatedArm final : public hal::mock::JointPlant {
 public:
  using Vector = Eigen::Matrix<double, 7, 1>;
  using Vector3 = Eigen::Vector3d;
  using Dynamics = ArmDynamics<double, 7>;

  /// The arm at rest at `q0` with the table plane (origin, unit normal away from the table).
  /// non_finite_input for NaN/Inf; degenerate_input for a zero normal; out_of_range for
  /// substeps < 1 or negative coefficients.
  static Result<SimulatedArm> create(const Dynamics& dynamics, const Vector3& table_origin,
                                     const Vector3& table_normal,
                                     const SimulatedArmParameters& parameters, const Vector& q0) {
    if (!table_origin.allFinite() || !table_normal.allFinite() || !q0.allFinite() ||
        !parameters.gravity.allFinite()) {
      return Status::non_finite_input;
    }
    if (!(table_normal.norm() > 1e-9)) {
      return Status::degenerate_input;
    }
    const double scalars[] = {
        parameters.tool_length_m,       parameters.coulomb_velocity_rad_s,
        parameters.table_stiffness_n_m, parameters.table_damping_n_s_m,
        parameters.table_friction,      parameters.table_friction_velocity_m_s};
    for (const double v : scalars) {
      if (!std::isfinite(v)) {
        return Status::non_finite_input;
      }
      if (v < 0.0) {
        return Status::out_of_range;
      }
    }
    if (parameters.substeps < 1 || !(parameters.coulomb_velocity_rad_s > 0.0) ||
        !(parameters.table_friction_velocity_m_s > 0.0)) {
      return Status::out_of_range;
    }
    return SimulatedArm(dynamics, table_origin, table_normal.normalized(), parameters, q0);
  }

  /// An outside force at the tool point (N, base frame), held until changed.
  void set_external_force(const Vector3& force) {
    external_ = force.allFinite() ? force : Vector3::Zero();
  }
  /// Takes the table away (contact lost) or puts it back.
  void set_table_present(bool present) { table_present_ = present; }

  const Vector& q() const { return q_; }
  const Vector& qd() const { return qd_; }
  const Vector3& tool_position() const { return tool_position_; }
  const Vector3& tool_velocity() const { return tool_velocity_; }
  /// The table's push on the tool along n (N, >= 0): the wiping force.
  double contact_normal_force() const { return contact_normal_; }
  const Dynamics& dynamics() const { return dynamics_; }

 private:
  SimulatedArm(const Dynamics& dynamics, const Vector3& origin, const Vector3& normal,
               const SimulatedArmParameters& parameters, const Vector& q0)
      : dynamics_(dynamics), origin_(origin), normal_(normal), parameters_(parameters), q_(q0) {
    qd_.setZero();
    update_tool();
    publish(dynamics_.bias(q_, qd_, parameters_.gravity));
  }

  void do_advance(const Joints& torque_nm, float dt_s) override {
    const double h = static_cast<double>(dt_s) / parameters_.substeps;
    Vector motor;
    for (int i = 0; i < 7; ++i) {
      motor(i) = static_cast<double>(torque_nm[static_cast<std::size_t>(i)]);
    }
    Dynamics::MassMatrix mass;
    Vector sensed = Vector::Zero();
    for (int s = 0; s < parameters_.substeps; ++s) {
      const Vector3 force = contact_force() + external_;
      Vector friction;
      for (int i = 0; i < 7; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const double v = qd_(i);
        friction(i) = parameters_.viscous_friction_nm_s[k] * v +
                      parameters_.coulomb_friction_nm[k] * v /
                          std::sqrt(v * v + parameters_.coulomb_velocity_rad_s *
                                                parameters_.coulomb_velocity_rad_s);
      }
      sensed += (motor - friction) / parameters_.substeps;
      const Vector tau = motor - friction + jacobian_.topRows<3>().transpose() * force -
                         dynamics_.bias(q_, qd_, parameters_.gravity);
      dynamics_.mass_matrix(q_, mass);
      const Vector qdd = mass.ldlt().solve(tau);
      qd_ += qdd * h;  // semi-implicit Euler: the velocity first, then the position with it
      q_ += qd_ * h;
      update_tool();
    }
    publish(sensed);
  }

  // The brakes sit on the motors' side: the sensors read what holds the links, g(q) less the
  // table's and the outside force's share.
  void do_brake() override {
    qd_.setZero();
    update_tool();
    const Vector3 force = contact_force() + external_;
    publish(dynamics_.bias(q_, qd_, parameters_.gravity) -
            jacobian_.topRows<3>().transpose() * force);
  }

  const Joints& position() const override { return q_float_; }
  const Joints& velocity() const override { return qd_float_; }
  const Joints& sensed() const override { return sensed_float_; }

  // The table pushes back where the tool point is below its plane (no pull), and rubs against
  // the tool's in-plane motion with μ·F_n.
  Vector3 contact_force() {
    contact_normal_ = 0.0;
    if (!table_present_) {
      return Vector3::Zero();
    }
    const double depth = -normal_.dot(tool_position_ - origin_);
    if (!(depth > 0.0)) {
      return Vector3::Zero();
    }
    const double normal_speed = normal_.dot(tool_velocity_);
    const double push =
        parameters_.table_stiffness_n_m * depth - parameters_.table_damping_n_s_m * normal_speed;
    if (!(push > 0.0)) {
      return Vector3::Zero();
    }
    contact_normal_ = push;
    const Vector3 sliding = tool_velocity_ - normal_ * normal_speed;
    const double eps = parameters_.table_friction_velocity_m_s;
    const Vector3 friction =
        -parameters_.table_friction * push * sliding / std::sqrt(sliding.squaredNorm() + eps * eps);
    return normal_ * push + friction;
  }

  void update_tool() {
    Eigen::Matrix3d rotation;
    tool_point_kinematics(dynamics_.chain(), q_, parameters_.tool_length_m, jacobian_,
                          tool_position_, rotation);
    tool_velocity_ = jacobian_.topRows<3>() * qd_;
  }

  void publish(const Vector& sensed) {
    for (int i = 0; i < 7; ++i) {
      q_float_[static_cast<std::size_t>(i)] = static_cast<float>(q_(i));
      qd_float_[static_cast<std::size_t>(i)] = static_cast<float>(qd_(i));
      sensed_float_[static_cast<std::size_t>(i)] = static_cast<float>(sensed(i));
    }
  }

  Dynamics dynamics_;
  Vector3 origin_;
  Vector3 normal_;
  SimulatedArmParameters parameters_;
  Vector q_;
  Vector qd_;
  Eigen::Matrix<double, 6, 7> jacobian_;
  Vector3 tool_position_ = Vector3::Zero();
  Vector3 tool_velocity_ = Vector3::Zero();
  Vector3 external_ = Vector3::Zero();
  double contact_normal_ = 0.0;
  bool table_present_ = true;
  Joints q_float_{};
  Joints qd_float_{};
  Joints sensed_float_{};
};

}  // namespace wiper::sim

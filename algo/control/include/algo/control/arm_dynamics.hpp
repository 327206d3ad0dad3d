#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <array>
#include <cstddef>

#include "algo/control/kinematic_chain.hpp"
#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/core/status.hpp"

namespace wiper {

/// One link's mass properties, in that link's DH frame (the frame KinematicChain::link_frames
/// gives for it). The inertia is about the centre of mass, along the DH frame's axes, as tensor
/// entries the way URDF writes them (ixy = −∫xy dm).
template <typename Scalar>
struct LinkInertia {
  Scalar mass_kg;
  std::array<Scalar, 3> com_m;  ///< centre of mass
  Scalar ixx;                   ///< kg·m²
  Scalar iyy;
  Scalar izz;
  Scalar ixy;
  Scalar ixz;
  Scalar iyz;
};

/// The mass properties of every link of an arm, with where they come from.
template <typename Scalar, int Joints>
struct ArmInertia {
  static constexpr std::size_t kJoints = static_cast<std::size_t>(Joints);
  const char* name;
  std::array<LinkInertia<Scalar>, kJoints> links;
  const char* source;  ///< repository, file and commit the numbers were taken from
  bool estimate;       ///< true: a documented guess, not identified or CAD values for this arm
};

/// Rigid-body dynamics of a fixed-base serial arm, τ = M(q) q̈ + C(q, q̇) q̇ + g(q), allocation-
/// free, for float and double. Every call does the forward kinematics once (link_frames) and
/// works in the base frame from there.
///
/// Cost, float on the Cortex-M4F (QEMU instruction counts, 7 joints at 2 rad): link_frames
/// ≈ 2 600 (its 7 sinf/cosf pairs ≈ 1 250), gravity ≈ 3 200, bias ≈ 5 300, mass_matrix ≈ 6 800.
/// Stack frames (gcc -fstack-usage, -O3): gravity ≈ 0.5 KiB, bias and mass_matrix ≈ 0.8 KiB in
/// float; double needs about twice that (the 7 link frames alone are 896 bytes).
///
/// Inputs are not checked per call (the 1 kHz path): a NaN in q gives NaN torques, so check
/// what comes out before it reaches a motor.
template <typename Scalar, int Joints>
class ArmDynamics {
 public:
  using Chain = KinematicChain<Scalar, Joints>;
  using Vector = typename Chain::Vector;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using MassMatrix = Eigen::Matrix<Scalar, Joints, Joints>;
  using Inertia = ArmInertia<Scalar, Joints>;

  /// The chain's own refusals (see KinematicChain::create); then non_finite_input for a NaN/Inf
  /// anywhere in the table; out_of_range for a negative mass or an inertia tensor no mass
  /// distribution can have (see physical()).
  static Result<ArmDynamics> create(const ArmModel<Scalar, Joints>& model, const Inertia& table) {
    Result<Chain> chain = Chain::create(model);
    if (!chain.ok()) {
      return chain.status();
    }
    for (const LinkInertia<Scalar>& link : table.links) {
      if (!is_finite(link.mass_kg) || !is_finite(link.com_m[0]) || !is_finite(link.com_m[1]) ||
          !is_finite(link.com_m[2]) || !is_finite(link.ixx) || !is_finite(link.iyy) ||
          !is_finite(link.izz) || !is_finite(link.ixy) || !is_finite(link.ixz) ||
          !is_finite(link.iyz)) {
        return Status::non_finite_input;
      }
    }
    for (const LinkInertia<Scalar>& link : table.links) {
      if (!(link.mass_kg >= Scalar(0)) || !physical(tensor(link))) {
        return Status::out_of_range;
      }
    }
    ArmDynamics dynamics(chain.value(), table);
    return dynamics;
  }

  const Chain& chain() const { return chain_; }
  const char* name() const { return name_; }
  const char* source() const { return source_; }
  bool estimate() const { return estimate_; }
  Scalar payload_mass() const { return payload_mass_; }

  /// Each joint's rotor inertia as seen at the joint (kg·m², gear ratio² · rotor, or what the
  /// joint's torque loop leaves of it): it adds to M's diagonal and to τ by q̈, nowhere else.
  /// Zero unless set. non_finite_input / out_of_range (negative) change nothing.
  Status set_rotor_inertia(const Vector& rotor_kg_m2) {
    if (!rotor_kg_m2.allFinite()) {
      return Status::non_finite_input;
    }
    if (rotor_kg_m2.minCoeff() < Scalar(0)) {
      return Status::out_of_range;
    }
    rotor_ = rotor_kg_m2;
    return Status::ok;
  }
  const Vector& rotor_inertia() const { return rotor_; }

  /// A point mass carried at `offset_m` in the flange frame (a tool, a sponge), added to the
  /// last link. mass 0 removes it. non_finite_input / out_of_range (mass < 0) leave the
  /// previous payload in place.
  Status set_payload(Scalar mass_kg, const Vector3& offset_m) {
    if (!is_finite(mass_kg) || !is_finite(offset_m(0)) || !is_finite(offset_m(1)) ||
        !is_finite(offset_m(2))) {
      return Status::non_finite_input;
    }
    if (!(mass_kg >= Scalar(0))) {
      return Status::out_of_range;
    }
    payload_mass_ = mass_kg;
    payload_offset_ = offset_m;
    fold_payload();
    return Status::ok;
  }

  /// g(q): the joint torques that hold the arm still against `gravity_world` (m/s², base frame,
  /// e.g. (0, 0, −9.81)). About 310 flops after the forward kinematics.
  Vector gravity(const Vector& q, const Vector3& gravity_world) const;

  /// τ = M(q) q̈ + C(q, q̇) q̇ + g(q), by recursive Newton-Euler in the base frame.
  Vector inverse_dynamics(const Vector& q, const Vector& qd, const Vector& qdd,
                          const Vector3& gravity_world) const {
    typename Chain::Frames frames;
    chain_.link_frames(q, frames);
    return inverse_dynamics(frames, qd, qdd, gravity_world);
  }

  /// The same from the link frames at q already computed (KinematicChain::link_frames).
  Vector inverse_dynamics(const typename Chain::Frames& frames, const Vector& qd, const Vector& qdd,
                          const Vector3& gravity_world) const;

  /// C(q, q̇) q̇ + g(q): what the controller adds so that the arm moves as if free of its own
  /// dynamics (Newton-Euler with q̈ = 0).
  Vector bias(const Vector& q, const Vector& qd, const Vector3& gravity_world) const {
    return inverse_dynamics(q, qd, Vector::Zero(), gravity_world);
  }
  Vector bias(const typename Chain::Frames& frames, const Vector& qd,
              const Vector3& gravity_world) const {
    return inverse_dynamics(frames, qd, Vector::Zero(), gravity_world);
  }

  /// C(q, q̇) q̇ alone (Coriolis and centrifugal torques).
  Vector coriolis(const Vector& q, const Vector& qd) const {
    return inverse_dynamics(q, qd, Vector::Zero(), Vector3::Zero());
  }

  /// M(q), symmetric positive definite, by the composite-rigid-body algorithm: M_kj (k <= j)
  /// is joint k's share of the momentum of links j…N−1 moving as one body at unit q̇_j. The
  /// composite is kept about its own centre of mass, so float does not lose the small wrist
  /// entries to metre-sized lever arms.
  void mass_matrix(const Vector& q, MassMatrix& out) const;

 private:
  static constexpr std::size_t kJoints = static_cast<std::size_t>(Joints);

  /// A link's mass properties in its DH frame, in the form the recursions use.
  struct Body {
    Scalar mass;
    Vector3 com;
    Matrix3 inertia;  // about com
  };

  ArmDynamics(const Chain& chain, const Inertia& table)
      : chain_(chain),
        name_(table.name),
        source_(table.source),
        estimate_(table.estimate),
        last_link_(table.links[kJoints - 1]) {
    for (std::size_t k = 0; k < kJoints; ++k) {
      bodies_[k] = body(table.links[k]);
    }
  }

  static Body body(const LinkInertia<Scalar>& link) {
    return {link.mass_kg, Vector3(link.com_m[0], link.com_m[1], link.com_m[2]), tensor(link)};
  }

  static Matrix3 tensor(const LinkInertia<Scalar>& link) {
    Matrix3 m;
    m << link.ixx, link.ixy, link.ixz,  //
        link.ixy, link.iyy, link.iyz,   //
        link.ixz, link.iyz, link.izz;
    return m;
  }

  /// |d|² E − d dᵀ: a point mass's inertia at offset d, per kilogram (the parallel-axis term).
  static Matrix3 shift(const Vector3& d) {
    return d.squaredNorm() * Matrix3::Identity() - d * d.transpose();
  }

  /// Some mass distribution has this inertia about its centre of mass iff its second moment
  /// Σ = ½ tr(I) E − I = ∫ r rᵀ dm is positive semi-definite; that also gives I ⪰ 0 and the
  /// triangle inequalities. Σ ⪰ 0 iff every principal minor is >= 0, each allowed a rounding
  /// slack relative to tr(I) to its degree (a thin rod or a point mass sits on the boundary).
  static bool physical(const Matrix3& inertia) {
    const Scalar trace = inertia.trace();
    const Matrix3 s = Scalar(0.5) * trace * Matrix3::Identity() - inertia;
    const Scalar eps = Scalar(1e-5);
    const Scalar slack1 = eps * trace;
    const Scalar slack2 = slack1 * trace;
    const Scalar slack3 = slack2 * trace;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (!(s(i, i) >= -slack1) || !(s(i, i) * s(j, j) - s(i, j) * s(i, j) >= -slack2)) {
        return false;
      }
    }
    return s.determinant() >= -slack3;
  }

  /// The table's last link with the payload merged in.
  void fold_payload() {
    Body& last = bodies_[kJoints - 1];
    last = body(last_link_);
    if (payload_mass_ > Scalar(0)) {
      // The flange frame is the last DH frame moved flange_d along its z axis.
      const Vector3 at = payload_offset_ + Vector3(Scalar(0), Scalar(0), chain_.model().flange_d);
      const Scalar mass = last.mass + payload_mass_;
      const Vector3 com = (last.mass * last.com + payload_mass_ * at) / mass;
      last.inertia += last.mass * shift(last.com - com) + payload_mass_ * shift(at - com);
      last.mass = mass;
      last.com = com;
    }
  }

  Chain chain_;
  const char* name_;
  const char* source_;
  bool estimate_;
  LinkInertia<Scalar> last_link_;  // as the table gives it, without the payload
  std::array<Body, kJoints> bodies_{};
  Scalar payload_mass_ = Scalar(0);
  Vector3 payload_offset_ = Vector3::Zero();
  Vector rotor_ = Vector::Zero();
};

template <typename Scalar, int Joints>
void ArmDynamics<Scalar, Joints>::mass_matrix(const Vector& q, MassMatrix& out) const {
  typename Chain::Frames frames;
  chain_.link_frames(q, frames);
  Vector3 axis;
  Vector3 point;
  Scalar mass = Scalar(0);
  Vector3 com = Vector3::Zero();
  Matrix3 inertia = Matrix3::Zero();  // about `com`, base axes
  for (int j = Joints - 1; j >= 0; --j) {
    const auto k = static_cast<std::size_t>(j);
    const Body& body = bodies_[k];
    const Matrix3 rotation = frames[k].template topLeftCorner<3, 3>();
    const Vector3 link_com = rotation * body.com + frames[k].template topRightCorner<3, 1>();
    const Matrix3 link_inertia = rotation * body.inertia * rotation.transpose();
    // Merge the link into the composite: masses add, the centre of mass is their weighted
    // mean, and each part's inertia moves to it by the parallel-axis theorem.
    const Scalar merged_mass = mass + body.mass;
    const Vector3 merged_com = merged_mass > Scalar(0)
                                   ? Vector3((mass * com + body.mass * link_com) / merged_mass)
                                   : link_com;
    inertia +=
        link_inertia + mass * shift(com - merged_com) + body.mass * shift(link_com - merged_com);
    mass = merged_mass;
    com = merged_com;
    // Unit rate of joint j: the composite turns about z_j through p_j. Its momentum is
    // m v_c (v_c = z_j × (c − p_j)) and its angular momentum about c is I z_j.
    chain_.joint_axis(frames, j, axis, point);
    const Vector3 linear = mass * axis.cross(com - point);
    const Vector3 angular = inertia * axis;
    // Joint i <= j feels that momentum's moment about its own axis.
    for (int i = 0; i <= j; ++i) {
      chain_.joint_axis(frames, i, axis, point);
      const Scalar value = axis.dot(angular + (com - point).cross(linear));
      out(i, j) = value;
      out(j, i) = value;
    }
  }
  out.diagonal() += rotor_;
}

template <typename Scalar, int Joints>
auto ArmDynamics<Scalar, Joints>::inverse_dynamics(const typename Chain::Frames& frames,
                                                   const Vector& qd, const Vector& qdd,
                                                   const Vector3& gravity_world) const -> Vector {
  // Outward: each link's angular velocity and acceleration and its centre of mass's linear
  // acceleration give the force and moment its motion needs. The base accelerates at −g,
  // which puts every weight into those inertial forces (no separate gravity term).
  std::array<Vector3, kJoints> forces;   // m a_c
  std::array<Vector3, kJoints> moments;  // I ω̇ + ω × I ω, about the centre of mass
  std::array<Vector3, kJoints> centres;  // of mass, base frame
  Vector3 omega = Vector3::Zero();
  Vector3 alpha = Vector3::Zero();
  Vector3 accel = -gravity_world;  // of `reference`, a point moving with the previous link
  Vector3 reference = Vector3::Zero();
  Vector3 axis;
  Vector3 point;
  for (int i = 0; i < Joints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body& body = bodies_[k];
    chain_.joint_axis(frames, i, axis, point);
    // The joint's point lies on its axis, so it moves with the previous link (and with this
    // one): carry the acceleration to it over the previous link's rigid motion.
    const Vector3 lever = point - reference;
    accel += alpha.cross(lever) + omega.cross(omega.cross(lever));
    reference = point;
    // The joint adds its rate about its axis; the axis itself turns with the previous link,
    // hence ω × z q̇ in the angular acceleration.
    alpha += axis * qdd(i) + omega.cross(axis * qd(i));
    omega += axis * qd(i);
    const Matrix3 rotation = frames[k].template topLeftCorner<3, 3>();
    centres[k] = rotation * body.com + frames[k].template topRightCorner<3, 1>();
    const Vector3 arm = centres[k] - point;
    forces[k] = body.mass * (accel + alpha.cross(arm) + omega.cross(omega.cross(arm)));
    // Euler's equation where the inertia is constant (the link frame), turned back to base.
    const Vector3 w = rotation.transpose() * omega;
    const Vector3 dw = rotation.transpose() * alpha;
    moments[k] = rotation * (body.inertia * dw + w.cross(body.inertia * w));
  }
  // Inward: the force and the moment about its joint point that each link needs from its
  // inboard neighbour = its own inertial force and moment plus what it passes on outboard.
  Vector tau;
  Vector3 force = Vector3::Zero();   // from link i onto link i+1
  Vector3 moment = Vector3::Zero();  // the same, about link i+1's joint point
  Vector3 outer_point = Vector3::Zero();
  for (int i = Joints - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    chain_.joint_axis(frames, i, axis, point);
    moment +=
        moments[k] + (centres[k] - point).cross(forces[k]) + (outer_point - point).cross(force);
    force += forces[k];
    outer_point = point;
    tau(i) = axis.dot(moment);
  }
  return tau + rotor_.cwiseProduct(qdd);
}

template <typename Scalar, int Joints>
auto ArmDynamics<Scalar, Joints>::gravity(const Vector& q, const Vector3& gravity_world) const
    -> Vector {
  typename Chain::Frames frames;
  chain_.link_frames(q, frames);
  // Everything outboard of joint i hangs off it as one rigid body, so only its total mass
  // and first moment (Σ m c, base frame) matter: sum them from the tip inwards.
  Scalar mass = Scalar(0);
  Vector3 first_moment = Vector3::Zero();
  Vector tau;
  Vector3 axis;
  Vector3 point;
  for (int i = Joints - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Body& body = bodies_[k];
    const auto& frame = frames[k];
    mass += body.mass;
    first_moment += body.mass * (frame.template topLeftCorner<3, 3>() * body.com +
                                 frame.template topRightCorner<3, 1>());
    chain_.joint_axis(frames, i, axis, point);
    // The weight Σ m g acts at the outboard centre of mass; holding still means cancelling
    // its moment about the axis: τ_i = z_i · ((Σ m c − Σ m · p_i) × (−g)).
    tau(i) = axis.dot((first_moment - mass * point).cross(-gravity_world));
  }
  return tau;
}

// On the host these compile once, in algo/control/src/ (float and double), and every other
// translation unit links them: each would otherwise compile the same decompositions again.
// The board builds instantiate them where used (the code the size and tick budgets measure).
#ifdef WIPER_ALGO_CONTROL_INSTANCES
extern template class ArmDynamics<float, 7>;
extern template class ArmDynamics<double, 7>;
#endif

}  // namespace wiper

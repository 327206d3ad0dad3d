#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "algo/control/arm_dynamics.hpp"
#include "algo/control/arm_models.hpp"
#include "algo/control/impedance_parameters.hpp"
#include "algo/control/inverse_kinematics.hpp"
#include "algo/control/reach_check.hpp"
#include "algo/control/table_frame.hpp"
#include "algo/core/result.hpp"

namespace wiper {

/// The robot cell wiper assumes unless told otherwise, defined once for the firmware, the host
/// simulation, the tools and the tests: a KUKA LWR4 with its drives' rotor inertia, a table in
/// the middle of the band it reaches with the tool pointing down, and the tool-down posture it
/// starts from.
template <typename Scalar>
struct Lwr4Cell {
  using Dynamics = ArmDynamics<Scalar, 7>;
  using Vector = Eigen::Matrix<Scalar, 7, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  /// Where the tool starts: this far over the table, pointing down.
  static constexpr Scalar kStartHeightM = Scalar(0.05);

  /// The LWR4's rigid-body model with the drives' rotor inertia (arm_models.hpp).
  static Result<Dynamics> dynamics() {
    Result<Dynamics> dynamics =
        Dynamics::create(arm_models::kuka_lwr4<Scalar>(), arm_models::kuka_lwr4_inertia<Scalar>());
    if (dynamics.ok()) {
      WIPER_TRY(dynamics->set_rotor_inertia(arm_models::drive_rotor_inertia<Scalar>()));
    }
    return dynamics;
  }

  /// The default table's origin: 0.58 m in front of the base and 0.25 m up, the middle of the
  /// LWR4's comfortable band with the tool down (elbow far from its limit, arm far from
  /// stretched; the band is about 0.35 m deep and wider across).
  static Vector3 default_table_origin() { return Vector3(Scalar(0.58), Scalar(0), Scalar(0.25)); }

  /// A horizontal table at `origin` as the cell lays tables out: normal up, plane x across in
  /// front of the arm (base −y), plane y away from it (base x). The errors of TableFrame::create.
  static Result<TableFrame<Scalar>> table_at(const Vector3& origin) {
    return table_at(origin, Vector3::UnitZ());
  }

  /// A surface at `origin` with `normal` (any length; inclined, or vertical as a window): plane
  /// x along base −y projected into it as on the horizontal table (plane y then climbs the
  /// slope, or the window), or along base x where the normal is base ±y itself. The errors of
  /// TableFrame::create.
  static Result<TableFrame<Scalar>> table_at(const Vector3& origin, const Vector3& normal) {
    const Scalar length = normal.norm();
    const bool across =
        is_finite(length) && length > Scalar(0) && abs(normal.y()) > Scalar(0.99) * length;
    return TableFrame<Scalar>::create(
        origin, normal, across ? Vector3::UnitX() : Vector3(Scalar(0), Scalar(-1), Scalar(0)));
  }

  /// The table until the bench sets another.
  static TableFrame<Scalar> default_table() { return table_at(default_table_origin()).value(); }

  /// Inverse kinematics for the tool point (the impedance law's tool length) as the cell uses
  /// it: from the elbow-up, tool-down seed.
  static InverseKinematics<Scalar, 7> inverse_kinematics() {
    InverseKinematics<Scalar, 7> ik;
    ik.tool_length_m = ImpedanceParameters<Scalar>{}.tool_length_m;
    return ik;
  }

  /// The posture the cell starts from on `table` and asks every reach from: the tool normal to
  /// it kStartHeightM over its origin, elbow up. On a horizontal table (normal +z) that is the
  /// tool-down posture (arm_models::kuka_lwr4_tool_down) itself. On any other, the tool is
  /// tilted from pointing down over the origin to along −n in steps of at most 10°, each solve
  /// starting from the last, so the elbow and wrist stay those of the tool-down posture as far
  /// as the arm allows (from the tool-down posture in one step the solver finds a vertical
  /// surface's pose rarely, and then with the wrist turned over). unreachable if a step fails.
  static Result<Vector> seed(const Dynamics& dynamics, const TableFrame<Scalar>& table) {
    Vector tool_down = arm_models::kuka_lwr4_tool_down<Scalar>();
    const Vector3 up = Vector3::UnitZ();
    const Scalar cosine = table.normal().dot(up);
    if (cosine >= Scalar(1) - Scalar(1e-6)) {
      return tool_down;
    }
    const Eigen::Matrix<Scalar, 3, 3> down =
        dynamics.chain().forward(tool_down).template topLeftCorner<3, 3>();
    const Scalar tilt = std::acos(cosine < Scalar(-1) ? Scalar(-1) : cosine);
    // The turn that takes up onto n (about any horizontal axis for a ceiling).
    const Vector3 across = up.cross(table.normal());
    const Vector3 axis =
        across.norm() > Scalar(1e-6) ? Vector3(across.normalized()) : Vector3::UnitX();
    const Scalar max_step = Scalar(10) * Scalar(3.14159265358979) / Scalar(180);
    const int steps = static_cast<int>(std::ceil(tilt / max_step));
    const Vector3 over = table.to_world(Scalar(0), Scalar(0), kStartHeightM);
    const InverseKinematics<Scalar, 7> ik = inverse_kinematics();
    Vector q = tool_down;
    for (int k = 0; k <= steps; ++k) {
      const Eigen::AngleAxis<Scalar> turn(tilt * Scalar(k) / Scalar(steps), axis);
      const Eigen::Matrix<Scalar, 3, 3> rotation = turn.toRotationMatrix() * down;
      Vector next;
      WIPER_TRY(ik.solve(dynamics.chain(), over, rotation, q, next));
      q = next;
    }
    return q;
  }

  /// The posture with the tool normal to `table`, `height_m` over table point (x, y), from
  /// seed(). unreachable beyond the arm, non_finite_input for NaN/Inf.
  static Result<Vector> tool_normal(const Dynamics& dynamics, const TableFrame<Scalar>& table,
                                    Scalar x, Scalar y, Scalar height_m) {
    const Result<Vector> from = seed(dynamics, table);
    WIPER_TRY(from.status());
    const Eigen::Matrix<Scalar, 3, 3> seed_rotation =
        dynamics.chain().forward(*from).template topLeftCorner<3, 3>();
    Vector q;
    WIPER_TRY(inverse_kinematics().solve(dynamics.chain(), table.to_world(x, y, height_m),
                                         table.tool_rotation_near(seed_rotation), *from, q));
    return q;
  }

  /// The reach check every planner of this cell asks (the board's `plan`, `wipe plan --arm
  /// lwr4`, `wipe sim`): the tool normal to `table` from seed(), the impedance law's tool
  /// length, joints kept out of the law's joint-limit zone. The errors of seed() and of
  /// ReachCheck::create.
  static Result<ReachCheck<Scalar, 7>> reach_check(const Dynamics& dynamics,
                                                   const TableFrame<Scalar>& table) {
    const Result<Vector> from = seed(dynamics, table);
    WIPER_TRY(from.status());
    const ImpedanceParameters<Scalar> parameters;
    ReachLimits<Scalar> limits;
    limits.joint_margin_rad = parameters.joint_limit_zone_rad;
    return ReachCheck<Scalar, 7>::create(dynamics.chain(), table, parameters.tool_length_m, *from,
                                         limits);
  }

  /// Where the tool starts: kStartHeightM over the table's origin.
  static Result<Vector> start_posture(const Dynamics& dynamics, const TableFrame<Scalar>& table) {
    return tool_normal(dynamics, table, Scalar(0), Scalar(0), kStartHeightM);
  }
};

}  // namespace wiper

#pragma once

#include <Eigen/Core>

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
    return TableFrame<Scalar>::create(origin, Vector3::UnitZ(),
                                      Vector3(Scalar(0), Scalar(-1), Scalar(0)));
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

  /// The posture with the tool pointing down `height_m` over table point (x, y), elbow up
  /// (near arm_models::kuka_lwr4_tool_down). unreachable beyond the arm, non_finite_input for
  /// NaN/Inf.
  static Result<Vector> tool_down(const Dynamics& dynamics, const TableFrame<Scalar>& table,
                                  Scalar x, Scalar y, Scalar height_m) {
    const Vector seed = arm_models::kuka_lwr4_tool_down<Scalar>();
    const Eigen::Matrix<Scalar, 3, 3> seed_rotation =
        dynamics.chain().forward(seed).template topLeftCorner<3, 3>();
    Vector q;
    WIPER_TRY(inverse_kinematics().solve(dynamics.chain(), table.to_world(x, y, height_m),
                                         table.tool_rotation_near(seed_rotation), seed, q));
    return q;
  }

  /// The reach check every planner of this cell asks (the board's `plan`, `wipe plan --arm
  /// lwr4`, `wipe sim`): the tool normal to `table` from the tool-down seed, the impedance
  /// law's tool length, joints kept out of the law's joint-limit zone. The errors of
  /// ReachCheck::create.
  static Result<ReachCheck<Scalar, 7>> reach_check(const Dynamics& dynamics,
                                                   const TableFrame<Scalar>& table) {
    const ImpedanceParameters<Scalar> parameters;
    ReachLimits<Scalar> limits;
    limits.joint_margin_rad = parameters.joint_limit_zone_rad;
    return ReachCheck<Scalar, 7>::create(dynamics.chain(), table, parameters.tool_length_m,
                                         arm_models::kuka_lwr4_tool_down<Scalar>(), limits);
  }

  /// Where the tool starts: kStartHeightM over the table's origin.
  static Result<Vector> start_posture(const Dynamics& dynamics, const TableFrame<Scalar>& table) {
    return tool_down(dynamics, table, Scalar(0), Scalar(0), kStartHeightM);
  }
};

}  // namespace wiper
